#include "motion/motion_spec.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "io/config.h"

namespace skinbot::motion {

namespace {

constexpr int kMaxFrames = 1000000;

std::string fmt(double x) {
  std::ostringstream ss;
  ss << x;
  return ss.str();
}

bool isLift(const std::string& gait) { return gait == "lift_single" || gait == "lift_double"; }

/// Step 1: the preset's defaults (duty factor, phase offsets, speed, periodicity, lifted feet).
void applyPresetDefaults(MotionSpec& s) {
  if (s.gait == "walk") {
    s.duty_factor = 0.75;
    s.phase_offsets = {0.25, 0.75, 0.0, 0.5};
  } else if (s.gait == "trot") {
    s.duty_factor = 0.5;
    s.phase_offsets = {0.0, 0.5, 0.5, 0.0};
  } else if (s.gait == "pace") {
    s.duty_factor = 0.5;
    s.phase_offsets = {0.0, 0.5, 0.0, 0.5};
  } else if (s.gait == "bound") {
    s.duty_factor = 0.5;
    s.phase_offsets = {0.0, 0.0, 0.5, 0.5};
  }
  const bool locomotion = isLocomotionGait(s.gait);
  s.periodic = locomotion;
  if (!locomotion) {
    s.speed_m_s = 0;
    s.stride_m = 0;
  }
  if (s.gait == "lift_single") s.lifted_feet = {"front_left"};
  if (s.gait == "lift_double") s.lifted_feet = {"front_left", "rear_right"};
}

/// Step 2: time keys (cycle, cycles, time step, duration) and the frame count.
void readTiming(const io::ConfigSection& m, MotionSpec& s) {
  s.cycle_s = m.number("cycle_s", 1e-3, 60.0, s.cycle_s);
  s.cycles = m.integer("cycles", 1, 100, s.cycles);
  s.timestep_s = m.number("timestep_s", 1e-4, 0.1, s.timestep_s);
  s.duration_s = m.number("duration_s", 1e-3, 600.0, s.duration_s);
  if (isLocomotionGait(s.gait)) {
    const double n = s.cycle_s / s.timestep_s;
    if (std::abs(n - std::round(n)) > 1e-6 * n)
      m.fail("cycle_s", "cycle_s = " + fmt(s.cycle_s) +
                            " s must be a whole number of timestep_s = " + fmt(s.timestep_s) +
                            " s (the footfall repeats frame for frame)");
  }
  if (static_cast<double>(planFrameCount(s)) > kMaxFrames)
    m.fail("timestep_s", "the motion would have more than " + std::to_string(kMaxFrames) +
                             " frames; use a larger timestep_s or a shorter motion");
}

/// Step 3: footfall keys (duty factor, phase offsets) of locomotion gaits.
void readFootfall(const io::ConfigSection& m, MotionSpec& s) {
  const bool locomotion = isLocomotionGait(s.gait);
  for (const char* key : {"duty_factor", "phase_offsets"})
    if (!locomotion && m.has(key))
      m.fail(key, "only walk, trot, pace and bound have a footfall pattern, not gait \"" + s.gait +
                      "\"");
  if (!locomotion) return;
  s.duty_factor = m.number("duty_factor", -1e9, 1e9, s.duty_factor);
  if (s.duty_factor <= 0.0 || s.duty_factor >= 1.0)
    m.fail("duty_factor", "value " + fmt(s.duty_factor) + " must lie strictly inside (0, 1)");
  const double per_cycle = std::round(s.cycle_s / s.timestep_s);
  if (s.duty_factor * per_cycle < 1.0 || (1.0 - s.duty_factor) * per_cycle < 1.0)
    m.fail("duty_factor", "value " + fmt(s.duty_factor) + " leaves stance or swing shorter than " +
                              "one frame of " + fmt(s.timestep_s) + " s in a " + fmt(s.cycle_s) +
                              " s cycle");
  if (m.has("phase_offsets")) {
    const std::vector<double> v = m.numbers("phase_offsets", 0.0, 1.0);
    if (v.size() != 4)
      m.fail("phase_offsets",
             "expected 4 values (front_left, front_right, rear_left, "
             "rear_right), got " +
                 std::to_string(v.size()));
    for (size_t k = 0; k < 4; ++k) {
      if (v[k] >= 1.0)
        m.fail("phase_offsets", std::string("value for ") + kFootOrder[k] + " is " + fmt(v[k]) +
                                    ", expected [0, 1)");
      s.phase_offsets[k] = v[k];
    }
  }
}

/// Step 4: speed, stride and turning; stride and speed must agree when both are given.
void readSpeed(const io::ConfigSection& m, MotionSpec& s) {
  const bool locomotion = isLocomotionGait(s.gait);
  if (!locomotion) {
    if (m.number("speed_m_s", 0.0, 2.0, 0.0) != 0.0)
      m.fail("speed_m_s", "gait \"" + s.gait + "\" stands in place: expected 0 or no key");
    if (m.number("turn_rate_rad_s", -10.0, 10.0, 0.0) != 0.0)
      m.fail("turn_rate_rad_s", "gait \"" + s.gait + "\" stands in place: expected 0 or no key");
    for (const char* key : {"stride_m", "sway_m"})
      if (m.has(key)) m.fail(key, "only walk, trot, pace and bound take this key");
    return;
  }
  const bool has_speed = m.has("speed_m_s"), has_stride = m.has("stride_m");
  s.speed_m_s = m.number("speed_m_s", 0.0, 2.0, s.speed_m_s);
  s.turn_rate_rad_s = m.number("turn_rate_rad_s", -10.0, 10.0, s.turn_rate_rad_s);
  s.sway_m = m.number("sway_m", 0.0, 0.5, s.sway_m);
  if (!has_stride) {
    s.stride_m = s.speed_m_s * s.cycle_s;
    return;
  }
  s.stride_m = m.number("stride_m", 0.0, 20.0);
  const double from_speed = s.speed_m_s * s.cycle_s;
  if (has_speed) {
    const double scale = std::max(std::abs(s.stride_m), std::abs(from_speed));
    if (std::abs(s.stride_m - from_speed) > 1e-6 * scale)
      m.fail("stride_m", "stride_m = " + fmt(s.stride_m) +
                             " m disagrees with speed_m_s x cycle_s = " + fmt(s.speed_m_s) + " x " +
                             fmt(s.cycle_s) + " = " + fmt(from_speed) +
                             " m (give one of them, or both agreeing to 1e-6 relative)");
  } else {
    s.speed_m_s = s.stride_m / s.cycle_s;
    if (s.speed_m_s > 2.0)
      m.fail("stride_m",
             "stride_m / cycle_s = " + fmt(s.speed_m_s) + " m/s is above the 2 m/s speed limit");
  }
}

/// Step 5: body and swing shape (COM height, step height, swing curve, periodicity).
void readShape(const io::ConfigSection& m, MotionSpec& s) {
  if (m.has("com_height_m")) s.com_height_m = m.number("com_height_m", 1e-3, 5.0);
  s.step_height_m = m.number("step_height_m", 0.0, 0.5, s.step_height_m);
  if (s.step_height_m == 0.0 && (isLocomotionGait(s.gait) || isLift(s.gait)))
    m.fail("step_height_m", "gait \"" + s.gait + "\" lifts feet: expected a height above 0");
  s.swing_curve = m.choice("swing_curve", {"cycloid", "sine", "bezier"}, s.swing_curve);
  s.periodic = m.boolean("periodic", s.periodic);
}

/// Step 6: lifted feet of lift_single / lift_double.
void readLiftedFeet(const io::ConfigSection& m, MotionSpec& s) {
  if (!isLift(s.gait)) {
    if (m.has("lifted_feet")) m.fail("lifted_feet", "only lift_single and lift_double lift feet");
    return;
  }
  if (m.has("lifted_feet")) s.lifted_feet = m.strings("lifted_feet");
  const size_t want = s.gait == "lift_single" ? 1 : 2;
  if (s.lifted_feet.size() != want)
    m.fail("lifted_feet", "gait \"" + s.gait + "\" lifts " + std::to_string(want) + " feet, got " +
                              std::to_string(s.lifted_feet.size()));
  for (size_t i = 0; i < s.lifted_feet.size(); ++i) {
    const std::string& f = s.lifted_feet[i];
    if (std::find(kFootOrder.begin(), kFootOrder.end(), f) == kFootOrder.end())
      m.fail("lifted_feet",
             "\"" + f + "\" is not a foot (front_left, front_right, rear_left, rear_right)");
    if (std::count(s.lifted_feet.begin(), s.lifted_feet.end(), f) > 1)
      m.fail("lifted_feet", "\"" + f + "\" is listed twice");
  }
}

}  // namespace

const std::vector<std::string>& gaitPresets() {
  static const std::vector<std::string> presets = {
      "walk", "trot", "pace", "bound", "stand", "lift_single", "lift_double", "ankle_fold"};
  return presets;
}

bool isLocomotionGait(const std::string& gait) {
  return gait == "walk" || gait == "trot" || gait == "pace" || gait == "bound";
}

int planFrameCount(const MotionSpec& s) {
  if (isLocomotionGait(s.gait)) {
    const double per_cycle = std::round(s.cycle_s / s.timestep_s);
    return static_cast<int>(std::min(per_cycle * s.cycles, 2.0 * kMaxFrames)) + 1;
  }
  return static_cast<int>(std::min(std::round(s.duration_s / s.timestep_s), 2.0 * kMaxFrames)) + 1;
}

MotionSpec readMotionSpec(const io::ConfigSection& m) {
  MotionSpec s;
  s.source = m.doc().file.string();
  const bool has_csv = m.has("targets_csv");
  if (has_csv && !m.has("gait"))
    s.gait = "csv";
  else
    s.gait = m.choice("gait", gaitPresets(), s.gait);
  applyPresetDefaults(s);
  readTiming(m, s);
  readFootfall(m, s);
  readSpeed(m, s);
  readShape(m, s);
  readLiftedFeet(m, s);
  if (has_csv) {
    if (s.gait == "ankle_fold")
      m.fail("targets_csv", "ankle_fold makes its own joint targets; drop targets_csv or the gait");
    s.targets_csv = m.file("targets_csv", true);
  }
  m.finish();
  return s;
}

PlannerWeights readPlannerWeights(const io::ConfigSection& planner) {
  PlannerWeights w;
  const io::ConfigSection st = planner.section("spacetime_weights", true);
  SpacetimeWeights& a = w.spacetime;
  a.torque = st.number("torque", 0.0, 1e6, a.torque);
  a.smoothness = st.number("smoothness", 0.0, 1e6, a.smoothness);
  a.com = st.number("com", 0.0, 1e6, a.com);
  a.end_effector = st.number("end_effector", 0.0, 1e6, a.end_effector);
  a.follow = st.number("follow", 0.0, 1e6, a.follow);
  a.orientation = st.number("orientation", 0.0, 1e6, a.orientation);
  st.finish();
  const io::ConfigSection fr = planner.section("frame_weights", true);
  FrameWeights& b = w.frame;
  b.smoothness = fr.number("smoothness", 0.0, 1e6, b.smoothness);
  b.follow = fr.number("follow", 0.0, 1e6, b.follow);
  b.orientation = fr.number("orientation", 0.0, 1e6, b.orientation);
  b.torque_smoothness = fr.number("torque_smoothness", 0.0, 1e6, b.torque_smoothness);
  b.no_sliding = fr.number("no_sliding", 0.0, 1e6, b.no_sliding);
  fr.finish();
  return w;
}

}  // namespace skinbot::motion
