#pragma once
/// The motion wish of a scenario (`[motion]`) and the planner's objective weights
/// (`[planner.spacetime_weights]`, `[planner.frame_weights]`), read and validated.
///
/// Foot order of every per-foot value: front_left, front_right, rear_left, rear_right.
/// World frame W as in motion/gait_plan.h: z up, x the heading at t = 0, ground z = 0; SI units.
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/types.h"

namespace skinbot::io {
class ConfigSection;
}

namespace skinbot::motion {

/// The legs in the order of `phase_offsets`.
inline constexpr std::array<const char*, 4> kFootOrder = {"front_left", "front_right", "rear_left",
                                                          "rear_right"};

/// The gait presets accepted by `[motion] gait`.
/// walk, trot, pace, bound: periodic locomotion (footfall from duty factor and phase offsets);
/// stand, lift_single, lift_double, ankle_fold: non-periodic motions of `duration_s`.
/// "csv" is set (never typed) when only `targets_csv` is given: all feet stand, the CSV drives.
const std::vector<std::string>& gaitPresets();

/// True for walk, trot, pace and bound.
bool isLocomotionGait(const std::string& gait);

/// The motion wish. Defaults depend on the gait (see readMotionSpec); every field is in SI units.
struct MotionSpec {
  std::string gait = "walk";  ///< one of gaitPresets(), or "csv"
  /// Fraction of the cycle each foot stands, (0, 1). Presets: walk 0.75, trot/pace/bound 0.5.
  double duty_factor = 0.75;
  /// Per foot (kFootOrder), in [0, 1): the phase of the cycle at which the foot touches down
  /// (its stance is phase in [offset, offset + duty_factor) modulo 1). Presets: walk
  /// (lateral sequence RL, FL, RR, FR) {0.25, 0.75, 0, 0.5}; trot (diagonal pairs)
  /// {0, 0.5, 0.5, 0}; pace (lateral pairs) {0, 0.5, 0, 0.5}; bound (front/rear) {0, 0, 0.5, 0.5}.
  std::array<double, 4> phase_offsets = {0.25, 0.75, 0.0, 0.5};
  double cycle_s = 2.5;        ///< gait cycle (s), [1e-3, 60]; a whole number of timestep_s
  int cycles = 1;              ///< cycles planned, [1, 100]
  double timestep_s = 0.005;   ///< frame time step (s), [1e-4, 0.1]
  double duration_s = 2.0;     ///< length of non-periodic motions (s), [1e-3, 600]
  double speed_m_s = 0.05;     ///< forward speed (m/s), [0, 2]; 0 for non-locomotion gaits
  double turn_rate_rad_s = 0;  ///< yaw rate (rad/s, about +z, left positive), [-10, 10]
  /// COM height target (m), (0, 5]; unset: the robot's rest COM height (restComHeight).
  std::optional<double> com_height_m;
  double sway_m = 0;  ///< lateral COM sway amplitude towards the support (m), [0, 0.5]
  /// Forward travel of a foot per swing (m, relative to the ground) = speed_m_s * cycle_s.
  double stride_m = 0.125;
  double step_height_m = 0.03;  ///< swing apex above the ground (m), [0, 0.5]
  /// Swing curve (u in [0, 1] the swing's progress, H = step_height_m, g the horizontal
  /// fraction of the stride, h the height):
  ///  "cycloid" (default): g = u - sin(2 pi u) / (2 pi), h = H (1 - cos(2 pi u)) / 2;
  ///  "sine":              g = (1 - cos(pi u)) / 2,      h = H sin(pi u);
  ///  "bezier":            g = quintic Bezier (0,0,0,1,1,1) = 10u^3 - 15u^4 + 6u^5,
  ///                       h = quartic Bezier (0, 0, 8H/3, 0, 0) = 16 H u^2 (1 - u)^2.
  /// All three start and end with zero horizontal velocity and reach H at u = 1/2.
  std::string swing_curve = "cycloid";
  /// The last frame should equal the first (joint angles). Default: true for locomotion gaits.
  bool periodic = true;
  /// lift_single / lift_double: the legs lifted (kFootOrder names). Defaults: {front_left};
  /// {front_left, rear_right}.
  std::vector<std::string> lifted_feet;
  /// Explicit joint targets (`targets_csv`, columns `time_s,<joint names>`, rad), resolved
  /// against the scenario's folder; empty when not given.
  std::filesystem::path targets_csv;
  /// #frames by #joints (robot joint order): targets_csv sampled at t_i = i * timestep_s
  /// (linear interpolation, held after the last row). Filled by the scenario loader, which
  /// knows the robot; empty when targets_csv is not given.
  std::vector<VecX> targets_rad;
  /// Where the spec came from, for messages: the scenario file (or "[motion]").
  std::string source = "[motion]";
};

/// Space-time objective weights (DESIGN.md; the seed paper's values as defaults).
struct SpacetimeWeights {
  double torque = 1e-2;       ///< a_t: |tau_i|^2
  double smoothness = 0.5;    ///< a_s: |q_(i+1) - 2 q_i + q_(i-1)|^2
  double com = 1.0;           ///< a_c: |COM_i - g_i|^2
  double end_effector = 1.0;  ///< a_e: |x_EE,i - e_i|^2
  double follow = 1.0;        ///< a_f: |q_i - qtilde_i|^2 (off in the first call)
  double orientation = 10.0;  ///< a_o: |psi_EE,i - n|^2 (flat soles near touch-down/lift-off)
};

/// Frame-by-frame objective weights (DESIGN.md).
struct FrameWeights {
  double smoothness = 1.0;         ///< a_S: |dq_i - dq_(i-1)|^2
  double follow = 10.0;            ///< a_F: |q_i + dq_i - qbar_(i+1)|^2
  double orientation = 2.0;        ///< a_O: |psi_EE - n|^2
  double torque_smoothness = 0.5;  ///< a_tau: |tau_i - tau_(i-1)|^2
  double no_sliding = 10.0;        ///< a_C: |E (x_EE,i - x_EE,(i-1))|^2 of supporting feet
};

/// Both weight tables of `[planner]`.
struct PlannerWeights {
  SpacetimeWeights spacetime;
  FrameWeights frame;
};

/// Reads and validates a `[motion]` table (absent table: the walk defaults). Preset defaults
/// come first, then the keys override them. Checks: every key's type and range; duty_factor
/// strictly inside (0, 1) with at least one frame of stance and of swing; 4 phase_offsets in
/// [0, 1); stride_m and speed_m_s agreeing to 1e-6 relative when both are given (stride alone
/// sets speed = stride / cycle); cycle_s a whole number of timestep_s; at most 1e6 frames;
/// keys that mean nothing for the gait (duty_factor, phase_offsets, stride_m, sway_m, speed and
/// turn rate other than 0 for non-locomotion gaits, lifted_feet outside the lifts, targets_csv
/// with ankle_fold); lifted_feet names and count. Unknown keys are errors.
/// Does not read targets_csv (the scenario loader does, against the robot).
/// Throws Error(kBadInput) "<file>:<line>: key 'motion.<key>': <what was expected>".
MotionSpec readMotionSpec(const io::ConfigSection& motion);

/// Reads `[planner]`'s `spacetime_weights` and `frame_weights` sub-tables (each optional, every
/// key optional, each weight in [0, 1e6]); other keys of `planner` are left to the caller.
PlannerWeights readPlannerWeights(const io::ConfigSection& planner);

/// Frames of the plan: cycles * cycle_s / timestep_s + 1 for locomotion gaits, else
/// round(duration_s / timestep_s) + 1.
int planFrameCount(const MotionSpec& spec);

}  // namespace skinbot::motion
