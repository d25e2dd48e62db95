#pragma once
/// A runnable scenario (examples/*.toml): which robot, which motion wish, which outputs.
#include <filesystem>
#include <optional>
#include <string>

#include "core/types.h"
#include "io/config.h"
#include "motion/alternation/alternation_options.h"
#include "motion/motion_spec.h"

namespace skinbot::pipeline {

/// The motion the user wishes for (`[motion]`): the full motion spec (motion/motion_spec.h),
/// targets_csv already sampled per frame against the scenario's robot.
using MotionWish = motion::MotionSpec;

/// What to write into the run directory.
struct OutputWish {
  bool renders = true;
  bool video = true;
  bool report = true;
  int width_px = 1280;   ///< [64, 7680]
  int height_px = 720;   ///< [64, 4320]
  double video_s = 6.0;  ///< turntable length until motion exists, [1, 600]
  int fps = 30;          ///< [1, 120]
  int msaa_samples = 4;  ///< [0, 16]
};

/// What `skinbot simulate` runs: the coupled skeleton + skin with ground contact.
struct SimulationWish {
  double duration_s = 2.0;      ///< (0, 600]
  std::string drive = "servo";  ///< servo | torque | imposed
  /// "rest": hold the rest pose; otherwise a CSV file (relative to the scenario) with a header
  /// "time_s,<joint names...>" giving servo targets / imposed angles (rad) or torques (N·m),
  /// linearly interpolated in time.
  std::string targets = "rest";
  std::filesystem::path targets_file;  ///< resolved when targets is a file
  int skin_vertices = 3000;            ///< [200, 200000]
  std::optional<double> youngs_modulus_pa;
  bool gravity = true;
  bool contact = true;
  /// Hold the root (torso) fixed at its rest pose: after every step the floating root's pose
  /// is reset and its velocity zeroed, so only the skin and the motors act on the joints.
  bool fixed_root = false;
  double friction_mu = 0.8;     ///< [0, 5]
  double kp_nm_per_rad = 20.0;  ///< servo gains
  double kd_nms_per_rad = 0.3;
  double skin_damping_per_s = 2.0;  ///< Rayleigh mass damping of the skin (1/s)
  int newton_iterations = 8;        ///< per step and contact round, [1, 100]
  /// Skin collision penalties: "none" (default), "bracing" (skin against capsules along the
  /// printed links), "self" (skin self-collision), "all".
  std::string collisions = "none";
  VecX initial_velocity;  ///< optional nv generalized velocity at t = 0
};

/// The design stage of `skinbot run` (as `skinbot design`): parts, molds, clearance, BOM.
struct DesignWish {
  bool enabled = true;
  int skin_vertices = 0;    ///< 0: the design default; else [200, 200000]
  bool fabrication = true;  ///< skin pieces and molds
};

struct Scenario {
  std::filesystem::path file;
  std::string name, description;
  std::filesystem::path robot_file;  ///< resolved robot.toml
  MotionWish motion;
  motion::PlannerWeights planner;  ///< [planner.spacetime_weights], [planner.frame_weights]
  /// [planner] skin_model, rounds_max, converge_joint_deg, converge_root_m, follow_growth,
  /// load_smoothing_frames
  motion::AlternationOptions alternation;
  double torque_limit_fraction = 1.0;  ///< [planner] torque_limit_fraction, [0, 1]
  /// [planner] servo_compensation: the plan's servo commands include the droop its torques
  /// cause (motion/servo_compensation.h); the baseline is never compensated.
  bool servo_compensation = true;
  /// [planner] enabled: `skinbot run` plans and checks [motion] (the plan stage of `skinbot
  /// plan`, into RUN_DIR/motion/); false: design, renders and turntable only.
  bool plan_in_run = true;
  OutputWish output;
  SimulationWish simulation;
  DesignWish design;
};

/// Loads and validates a scenario; errors name the file, line and key. The robot
/// reference is resolved (path relative to the scenario, or a built-in robot name).
/// With `[motion] targets_csv` the robot is loaded (without its mesh) to check the CSV's
/// joint names, and the CSV is sampled at every plan frame (MotionSpec::targets_rad); a
/// CSV-only motion (no `gait`) lasts until the CSV's last row unless duration_s is given.
Scenario loadScenario(const std::filesystem::path& file);
/// As loadScenario, from an already parsed document (e.g. a [[variant]] merged into its
/// scenario, pipeline/variants.h). The root's `variant` tables are left to pipeline/variants.
Scenario loadScenarioDoc(const io::ConfigDoc& doc);

}  // namespace skinbot::pipeline
