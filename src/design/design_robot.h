#pragma once
/// The design stage as one driver: from a loaded robot (body surface in the world frame,
/// skeleton placed or embedded) to a skin that can be simulated and parts that can be
/// printed and molded (issue "Design stage"; seed paper, design and fabrication).
///
/// Named stages, each timed in DesignedRobot::times:
///   skeletal_line  mean-curvature-flow skeletal line of the body, labelled
///   surface        the skin's outer surface at the requested resolution
///   folding        gear-teeth folding regions cut into it (robot.skin.folding_regions)
///   skin_shell     the hollow tetrahedral shell (4 mm, 8 mm at the feet by default)
///   glue           glue vertices on the bracing bands, skinning, sole patches
///   parts          printed links with motor bays and pilot holes, trimmed where they come
///                  closer to the skin than the clearance; bracing units
///   mass           per-link mass properties from the parts; skin mass; payload balance
///   clearance      skeleton parts against the skin's hollow
///   pieces, molds  skin pieces (one per limb, two for the torso) and their molds
#include <optional>
#include <string>
#include <vector>

#include "core/timer.h"
#include "design/clearance.h"
#include "design/fabrication/skin_mold.h"
#include "design/fabrication/skin_pieces.h"
#include "design/flat_soles.h"
#include "design/folding_regions.h"
#include "design/glue_vertices.h"
#include "design/parts/bill_of_materials.h"
#include "design/parts/bracing_unit.h"
#include "design/parts/link_mass.h"
#include "design/parts/link_part.h"
#include "design/robot_spec.h"
#include "design/skeletal_line.h"
#include "design/skin_shell.h"
#include "design/sole_patches.h"
#include "mesh/surface_smoothing.h"

namespace skinbot::design {

struct DesignOptions {
  /// Target vertex count of the tetrahedral skin (one prism layer: twice the outer
  /// surface's); 0 = robot.skin.tet_mesh_vertices. [200, 500000] when set.
  int skin_vertices = 0;
  /// Required gap (m, >= 0) between every skeleton part (printed links, servos, bracing
  /// units) and the skin's inner surface. 0 = robot.design_clearance_m.
  std::optional<double> clearance_m;
  double clearance_spacing_m = 0.003;  ///< surface sampling for the clearance check (m, > 0)
  bool skeletal_line = true;           ///< extract (and report) the skeletal line
  bool fabrication = true;             ///< skin pieces and molds
  /// Flat soles cut and refined where a mesh body's foot has too little flat region for its
  /// sole patches (design/flat_soles.h); off: the soles are what the remeshed body gives.
  bool cut_soles = true;
  FlatSoleOptions soles;
  LinkPartOptions parts;
  BracingOptions bracing;
  GlueOptions glue;
};

/// Per link: the printed part, bracing unit (if the link carries skin) and mass.
struct DesignedLink {
  LinkPart part;
  std::optional<BracingUnit> bracing;
  LinkMassProperties mass;
};

struct DesignedRobot {
  RobotSpec robot;  ///< the input with link masses, COMs and inertias from the parts
  std::optional<SkeletalLine> skeletal_line;
  TriMesh smooth_surface;  ///< the skin's outer surface before folding (m, world, rest)
  TriMesh outer_surface;   ///< after folding: the skin shell's outer surface
  /// Vertices of the remeshed surface relaxed because no offset direction left them inward
  /// (spikes and pinches of a scan; see mesh::relaxInvisibleVertices).
  mesh::VisibilityRelaxReport surface_relax;
  /// > 0 when the body had sheets too thin for the skin mesh and was dilated by this (m).
  double body_dilation_m = 0;
  FoldingReport folding;
  SkinShell shell;
  GlueVertices glue;
  VecXi skinning;  ///< #shell.tets.V: the link each skin vertex follows
  std::vector<SolePatch> soles;
  FlatSoleReport flat_soles;        ///< the soles cut and refined (mesh bodies), per foot
  std::vector<DesignedLink> links;  ///< #robot.links
  double skeleton_mass_kg = 0;      ///< printed parts + servos + bracing + screws
  double skin_mass_kg = 0;          ///< shell volume x rubber density
  double payload_kg = 0;            ///< balance to robot.total_mass_kg (controller, battery)
  double weight_kg = 0;             ///< skeleton + skin + payload
  ClearanceReport clearance;
  /// Printed parts trimmed to keep the clearance (link name, resin volume removed in m³).
  std::vector<std::pair<std::string, double>> trimmed_parts;
  BillOfMaterials bom;
  std::vector<fabrication::SkinPiece> pieces;
  std::vector<fabrication::SkinMold> molds;
  StageTimes times;
  std::vector<std::string> warnings;  ///< things a maker should look at (the commands log them)
};

/// Runs the design stages on `robot` (loadRobot's result: body_mesh watertight, in metres,
/// world frame at rest). Throws Error(kBadInput) naming the stage and what is wrong (e.g. a
/// skinned link without glue vertices, a folding region that does not fit) and
/// Error(kNumerical) when meshing fails. The clearance is reported, not thrown: callers
/// decide (DesignedRobot::clearance.ok()). Deterministic.
DesignedRobot designRobot(const RobotSpec& robot, const DesignOptions& options = {});

}  // namespace skinbot::design
