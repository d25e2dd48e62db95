#pragma once
/// Options of one folding region (see design/folding_regions.h), in a header of its own so
/// that robot_spec.h can hold a list of them without including the algorithm.
#include <string>

namespace skinbot::design {

/// One folding region at one joint. Widths are arc lengths (m) on the smooth surface.
struct FoldingRegionSpec {
  std::string joint;             ///< joint name, e.g. "front_left_ankle" (SkeletonLink::joint_name)
  bool enabled = true;           ///< false: listed but not cut
  double tooth_depth_m = 0.008;  ///< radial depth of each groove (m), (0, 0.05]
  /// Width of a tooth (the ridge between two grooves, from mid-flank to mid-flank, m). Its
  /// flat top (width - flank) and its base at the groove bottom (radially scaled) must both
  /// stay >= 2.4 x the shell thickness hollowed under it (checked), (0, 0.1].
  double tooth_width_m = 0.016;
  double gap_width_m = 0.010;         ///< width of a groove at mid-flank (m), > flank_width_m
  double flank_width_m = 0.006;       ///< width of each smoothstep flank (m), (0, gap_width_m)
  int tooth_count = 2;                ///< grooves on each bent side, [1, 12]
  bool both_sides = true;             ///< grooves on both sides of the bend (joints bend both ways)
  double axial_half_width_m = 0.015;  ///< grooves span |axial offset| <= this (m), > 0
  double axial_fade_m = 0.006;        ///< depth fades to 0 over this much at the ends (m), > 0
  /// Groove bottoms stay at least this far from the axis (room for the servo/bracing, m);
  /// a region whose bottom would come closer is an error.
  double clearance_radius_m = 0.012;
  /// Shell thickness under the region (m); 0 = the skin's default there.
  double shell_thickness_m = 0.0;
  /// Refinement: edges in the region are split until <= min(tooth, gap width) / this.
  double edges_per_width = 3.0;
};

}  // namespace skinbot::design
