#pragma once
/// The servo program: a plan's joint angles as the hobby servos play them. Per motor joint
/// (RobotSpec::links with `motor`, in joint order; passive joints skipped) the commanded angle
/// in degrees and the pulse width in microseconds, on the servos' own frame clock (50 Hz for
/// the MG995R), within the joint limits and the servo's speed. What the servos cannot follow
/// (a step faster than the speed limit, a target outside the limits) is counted per servo and
/// written out, never hidden.
///
/// Angles are joint angles about each joint's axis (RobotSpec::links[i].axis_W at rest), 0 at
/// the rest pose. Pulse mapping (ServoPulseMapping), per servo s with direction sign d_s:
///   pulse_us = neutral_us + d_s * us_per_deg * angle_deg
/// defaults: 1500 µs at angle 0, 500..2500 µs for -90..+90° (11.11 µs/°).
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/types.h"
#include "design/robot_spec.h"

namespace skinbot::motion {

/// Angle-to-pulse mapping of a hobby servo (MG995R defaults).
struct ServoPulseMapping {
  double neutral_us = 1500.0;        ///< pulse at joint angle 0 (µs), [min_pulse_us, max_pulse_us]
  double us_per_deg = 2000.0 / 180;  ///< pulse change per degree (µs/°), > 0
  double min_pulse_us = 500.0;       ///< shortest pulse the servo accepts (µs), > 0
  double max_pulse_us = 2500.0;      ///< longest pulse the servo accepts (µs), > min_pulse_us
};

/// Options of makeServoProgram.
struct ServoProgramOptions {
  double frame_rate_hz = 50.0;  ///< servo frame rate (Hz), (0, 1000]; 50 Hz = 20 ms frames
  ServoPulseMapping mapping;
  /// Direction sign per motor joint name (+1 or -1): -1 where the servo is mounted so that a
  /// positive joint angle needs a shorter pulse. Joints not named: +1. An unknown name or a
  /// sign other than ±1 is an error naming it.
  std::map<std::string, int> direction;
  /// Arduino pin per servo in program order; empty: 2, 3, 4, ... (0 and 1 are the serial
  /// port). Each >= 2, no pin twice, one per motor joint.
  std::vector<int> pins;
  /// Fraction of RobotSpec::motor.max_speed_rad_s the program may use, (0, 1]; 1 = the
  /// datasheet no-load speed, each frame moves at most max_speed × fraction / frame_rate_hz.
  double speed_fraction = 1.0;
  /// The input series is one period of a cyclic motion (its last sample is the first one's
  /// successor): frames stop before the end time, so a looping player does not hold the
  /// start pose twice. Otherwise the last frame is at or just before the end time.
  bool periodic = false;
};

/// One servo of the program.
struct ServoChannel {
  std::string joint;                    ///< RobotSpec::links[link].joint_name
  int link = -1;                        ///< index into RobotSpec::links
  int joint_index = -1;                 ///< index into the input joint-angle vectors (= link - 1)
  int pin = -1;                         ///< Arduino pin driving the servo's signal wire
  int direction = 1;                    ///< pulse direction sign, ±1
  double lower_rad = 0, upper_rad = 0;  ///< joint limits used for clamping (rad)
  /// Frames whose (clamped) target was more than one speed-limited step away from the
  /// previous frame's command: there the program lags the plan.
  int limited_frames = 0;
  /// Frames whose interpolated target lay outside [lower_rad, upper_rad].
  int clamped_frames = 0;
  double max_lag_rad = 0;          ///< largest |command - clamped target| over the frames (rad)
  double loop_step_rad = 0;        ///< |command(first frame) - command(last frame)| (rad)
  bool loop_step_limited = false;  ///< loop_step_rad exceeds one speed-limited step
};

/// The program: frame k at time_s[k], one column per servo.
struct ServoProgram {
  std::string robot;        ///< RobotSpec::name
  std::string servo_model;  ///< RobotSpec::motor.model
  double frame_rate_hz = 50.0;
  ServoPulseMapping mapping;
  double max_speed_rad_s = 0;  ///< speed the limiter used (rad/s): motor speed × fraction
  double max_step_rad = 0;     ///< largest move per frame (rad): max_speed_rad_s / rate
  bool periodic = false;       ///< ServoProgramOptions::periodic
  std::vector<ServoChannel> servos;
  std::vector<double> time_s;  ///< #frames: t_s[0] + k / frame_rate_hz (s)
  MatX angle_deg;              ///< #frames by #servos commanded joint angle (°)
  Eigen::MatrixXi pulse_us;    ///< #frames by #servos pulse width (µs), rounded

  [[nodiscard]] int frames() const { return static_cast<int>(time_s.size()); }
  [[nodiscard]] int numServos() const { return static_cast<int>(servos.size()); }
  [[nodiscard]] int limitedFrames() const;  ///< sum over servos
  [[nodiscard]] int clampedFrames() const;  ///< sum over servos
};

/// Pulse width (µs, not rounded) for joint angle `angle_rad` on a servo with direction ±1.
double servoPulseUs(const ServoPulseMapping& mapping, double angle_rad, int direction);

/// Builds the servo program of `robot` from a joint-angle series.
/// Inputs: t_s #samples (s), strictly increasing, >= 2 samples; joint_angles_rad #samples
/// vectors of #joints = robot.links.size() - 1 angles (rad), joint j belongs to links[j + 1]
/// (the order of design::toMultibodyModel). Steps: resample to options.frame_rate_hz by linear
/// interpolation, clamp to the joint limits, limit each frame's move to max_step_rad (the
/// first frame is the clamped target: the servos are attached there), map to pulses.
/// Throws Error(kBadInput) for inconsistent sizes, non-increasing or non-finite input, bad
/// options, and a motor joint whose limits need pulses outside [min_pulse_us, max_pulse_us]
/// (the message names the joint, its limits and the pulses they need).
ServoProgram makeServoProgram(const design::RobotSpec& robot, const std::vector<double>& t_s,
                              const std::vector<VecX>& joint_angles_rad,
                              const ServoProgramOptions& options = {});

/// CSV: header `time_s,<joint>_deg...,<joint>_us...` (servo order), one line per frame.
std::string servoProgramCsv(const ServoProgram& program);

/// JSON description: robot, servo model, frame rate, frames, duration, mapping, speed limit,
/// and per servo its joint, pin, direction, limits, limited/clamped frame counts and lags.
std::string servoProgramJson(const ServoProgram& program);

/// Write servoProgramCsv / servoProgramJson atomically (io/atomic_file.h). Throw Error(kIo).
void writeServoProgramCsv(const std::filesystem::path& path, const ServoProgram& program);
void writeServoProgramJson(const std::filesystem::path& path, const ServoProgram& program);

}  // namespace skinbot::motion
