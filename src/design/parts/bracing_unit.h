#pragma once
/// Bracing units (seed paper): a 3D-printed part between a link and the skin, shaped like
/// the skin (it follows the skin's inner surface around the link over the glue band) and
/// hollowed with holes to save weight. The skin's glue vertices are where it touches it.
///
/// Construction (exact booleans, mesh/mesh_boolean.h):
///   (inner-surface solid, offset inward by gap_m)
///     ∩ cylinder about the link's segment over the glue band (radius: farthest glue
///       vertex + radial_margin_m)
///     \ the link's part envelope (beam and motor housings grown by link_clearance_m)
///     \ radial weight-saving holes (skipping directions that would drill out glue vertices).
#include <string>
#include <vector>

#include "core/types.h"
#include "design/parts/link_part.h"
#include "design/robot_spec.h"
#include "design/skin_shell.h"
#include "mesh/tri_mesh.h"

namespace skinbot::design {

struct BracingOptions {
  /// The outer surface lies this far inside the skin's inner surface (m), [0, 0.003]. 0: the
  /// unit touches the skin (the glue layer is not modelled). > 0 offsets the inner surface's
  /// vertices along their normals, which must not make it self-intersect.
  double gap_m = 0.0;
  double radial_margin_m = 0.004;   ///< bounding cylinder beyond the farthest glue vertex (m), >= 0
  double link_clearance_m = 0.001;  ///< gap to the link's beam and housings (m), >= 0
  int holes = 8;                    ///< radial weight-saving holes around the link, >= 0
  /// Hole diameter as a fraction of the band length, (0, 0.8]; capped so neighbouring holes
  /// keep material between them at the beam surface.
  double hole_diameter_fraction = 0.5;
  double hole_glue_margin_m = 0.003;  ///< holes keep this far from every glue vertex (m), >= 0
  int cylinder_segments = 48;         ///< segments of the bounding cylinder, >= 8
};

/// One bracing unit.
struct BracingUnit {
  int link = -1;
  std::string link_name;
  TriMesh mesh_W;             ///< closed, outward (m), world at rest; empty if nothing remains
  TriMesh mesh_L;             ///< the same in the link frame (world axes, origin p_WJ)
  double volume_m3 = 0;       ///< enclosed volume
  double outer_radius_m = 0;  ///< radius of the bounding cylinder
  int holes_drilled = 0;      ///< weight-saving holes actually cut
  int components = 0;         ///< connected components of mesh_W
};

/// The skin's inner surface as a closed, outward-oriented solid boundary: the inner-layer
/// vertices of `shell` (SkinShell::innerVertex) and its inner faces, flipped if needed so
/// that the enclosed volume is positive. V #n by 3 (m, world at rest).
TriMesh skinInnerSolid(const SkinShell& shell);

/// Builds the bracing unit of robot.links[link] from its printed part (buildLinkPart), the
/// skin's inner-surface solid (closed, outward, not self-intersecting; e.g. skinInnerSolid),
/// the link's glue points (world, at rest; at least one) and the glue band
/// [band_start, band_end] (fractions of the link's segment, 0 <= start < end <= 1).
/// Throws Error(kBadInput) for bad options, no glue points, or an invalid inner surface.
BracingUnit buildBracingUnit(const RobotSpec& robot, int link, const LinkPart& part,
                             const TriMesh& inner_solid, const std::vector<Vec3>& glue_points_W,
                             double band_start, double band_end,
                             const BracingOptions& options = {});

}  // namespace skinbot::design
