#pragma once
/// The alternation's settings (scenario [planner] keys; motion/alternation/alternation.h), in a
/// header of their own so that configuration code does not include the planner.
#include <string>

namespace skinbot::motion {

struct AlternationOptions {
  std::string skin_model = "full";  ///< "none" | "mass" | "full"
  int max_rounds = 3;               ///< space-time rounds after round 0 ("full"), [0, 50]
  double joint_tol_rad = 1.0 * 3.14159265358979 / 180.0;  ///< convergence: every joint angle
  double root_tol_m = 0.005;                              ///< convergence: root position
  double follow_growth = 1.1;       ///< a_f factor per round (>= 1)
  int load_smoothing_frames = 2;    ///< moving average +-frames of the skin loads (>= 0)
  /// "full": each round also runs the frame-by-frame QPCC pass along the plan (the skin's full
  /// dynamics under the motor limits); its stepped states give the skin loads and its
  /// configurations the next round's follow targets (the check's where it stopped early).
  bool frame_by_frame = true;
};

/// Checks ranges and the skin model's name; throws Error(kBadInput) naming the option.
void validateAlternationOptions(const AlternationOptions& o);

}  // namespace skinbot::motion
