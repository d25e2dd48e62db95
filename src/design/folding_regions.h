#pragma once
/// Folding regions (seed paper Fig. 8): gear-teeth grooves cut into the body surface around
/// a joint so that bending opens and closes folds instead of stretching the rubber.
///
/// The cut is the CSG difference of the body and a gear-like volume swept about the joint
/// axis: around the axis line (p_WJ, axis_W of the child link) the angle is split into
/// teeth; in each tooth's gap (groove) the surface is moved radially inward (towards the
/// axis) by the tooth depth, with short smoothstep flanks, and the grooves run parallel to
/// the axis over an axial half-width, fading out at its ends. The mesh is first refined
/// locally (conforming red-green midpoint subdivision) so the grooves are resolved; the rest
/// of the mesh is unchanged. The skin shell is hollowed afterwards (buildSkinShell), so each
/// tooth (the ridge between two grooves) must stay wider than twice the shell thickness down
/// to the groove bottom; the options are validated for that.
#include <string>
#include <vector>

#include "core/types.h"
#include "design/folding_region_spec.h"
#include "design/robot_spec.h"
#include "design/skin_shell.h"
#include "mesh/implicit_shape.h"
#include "mesh/tri_mesh.h"

namespace skinbot::io {
class ConfigSection;
}

namespace skinbot::design {

/// The resolved geometry of one region (frames world, rest pose).
struct FoldingGeometry {
  FoldingRegionSpec spec;
  int link = -1;                ///< child link of the joint
  Vec3 p_WJ = Vec3::Zero();     ///< joint point (m)
  Vec3 axis_W = Vec3::UnitX();  ///< joint axis (unit)
  Vec3 bend_W =
      Vec3::UnitY();  ///< angle 0: the bent side, perpendicular to the mean link direction
  Vec3 side_W = Vec3::UnitZ();  ///< axis x bend (angle +90 degrees)
  /// Per side (0: bend_W, 1: -bend_W): surface radius at the side centre (m; 0 if unused)
  /// and the angles (rad, about axis_W from bend_W) of the groove centres.
  double surface_radius_m[2] = {0, 0};
  std::vector<double> groove_angle_rad[2];
  double thickness_m = 0;  ///< shell thickness the teeth were validated for (m)
};

/// What applyFoldingRegions did at one joint.
struct FoldingJointReport {
  std::string joint;
  FoldingGeometry geometry;
  int grooves_planned = 0;  ///< tooth_count x sides
  int grooves_cut = 0;      ///< grooves with a vertex moved >= 90% of the tooth depth
  int vertices_moved = 0;
  double max_depth_m = 0;      ///< largest radial displacement (m)
  double area_added_m2 = 0;    ///< fold area minus the smooth area of the same faces (m^2)
  std::vector<int> vertices;   ///< moved vertices (rows of the folded mesh), ascending
  double min_thickness_m = 0;  ///< shell thickness at the moved vertices (measureFoldingShell)
  double mean_thickness_m = 0;
};

struct FoldingReport {
  std::vector<FoldingJointReport> joints;  ///< enabled regions, in spec order
  int vertices_before = 0, vertices_after = 0, faces_before = 0, faces_after = 0;
  int refinement_rounds = 0;
  double area_before_m2 = 0, area_after_m2 = 0;
  double refine_s = 0, cut_s = 0;  ///< wall-clock seconds of the two stages
};

/// The default regions of a robot: every joint whose template name is "ankle" (the seed
/// paper's folding experiment drives an ankle to +-70 degrees), with default options and
/// shell_thickness_m = robot.skin.thickness_m (the ankle lies on the foot-zone boundary,
/// where the 8 mm foot skin would not fit between 8 mm deep grooves).
std::vector<FoldingRegionSpec> defaultFoldingRegions(const RobotSpec& robot);

/// Resolves one region on the smooth surface `outer` (closed, outward, m): joint frame,
/// surface radius on each side, groove angles, and validates the options against the skin
/// thickness there (foot-zone rule of robot.skin at the region, or shell_thickness_m).
/// Throws Error(kBadInput) naming the joint and the violated bound.
FoldingGeometry resolveFoldingRegion(const TriMesh& outer, const RobotSpec& robot,
                                     const FoldingRegionSpec& spec);

/// Radial groove depth (m, >= 0) the cut gives at point p_W of the smooth surface.
double grooveDepthAt(const FoldingGeometry& g, const Vec3& p_W);

/// Cuts the enabled regions into `outer` (closed, manifold, outward; m, world at rest):
/// local refinement, then radial displacement of the connected surface patch around each
/// joint. Returns the folded mesh (closed, manifold, outward; vertices of the input keep
/// their rows and, outside the regions, their positions). `report` (optional) gets the
/// per-joint numbers. Throws Error(kBadInput) for unknown joints or bad options,
/// Error(kNumerical) if the result is not watertight.
TriMesh applyFoldingRegions(const TriMesh& outer, const RobotSpec& robot,
                            const std::vector<FoldingRegionSpec>& regions,
                            FoldingReport* report = nullptr);

/// The SkinBody for a folded surface of an implicit body: skinBodyFromShape(shape,
/// robot.skin), no medial clamp at the moved vertices (the teeth were validated instead:
/// the shape's field does not see the grooves), and each region's shell_thickness_m (if set)
/// at its moved vertices. `folded` is applyFoldingRegions' result, `report` its report.
SkinBody foldedSkinBody(const mesh::ImplicitShape& shape, const RobotSpec& robot,
                        const TriMesh& folded, const FoldingReport& report);

/// Fills min/mean_thickness_m of each joint from the shell built on the folded surface.
void measureFoldingShell(const SkinShell& shell, FoldingReport& report);

/// Reads `[[skin.folding_region]]` tables from the robot file's [skin] section: keys
/// joint (required), enabled, tooth_depth_m, tooth_width_m, gap_width_m, flank_width_m,
/// tooth_count, both_sides, axial_half_width_m, axial_fade_m, clearance_radius_m,
/// shell_thickness_m; defaults as FoldingRegionSpec. Unknown keys are errors (file:line).
/// Returns an empty list when there are none.
std::vector<FoldingRegionSpec> readFoldingRegions(const io::ConfigSection& skin);

}  // namespace skinbot::design
