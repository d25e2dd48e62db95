#include "motion/servo_program.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>

#include "core/error.h"
#include "io/atomic_file.h"

namespace skinbot::motion {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::string num(double v, const char* fmt = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

void validateOptions(const ServoProgramOptions& o) {
  if (!(o.frame_rate_hz > 0 && o.frame_rate_hz <= 1000))
    throwBadInput("ServoProgramOptions.frame_rate_hz must be in (0, 1000] Hz, got " +
                  num(o.frame_rate_hz));
  if (!(o.speed_fraction > 0 && o.speed_fraction <= 1))
    throwBadInput("ServoProgramOptions.speed_fraction must be in (0, 1], got " +
                  num(o.speed_fraction));
  const ServoPulseMapping& m = o.mapping;
  if (!(m.min_pulse_us > 0 && m.max_pulse_us > m.min_pulse_us && m.max_pulse_us <= 10000))
    throwBadInput("ServoPulseMapping: need 0 < min_pulse_us < max_pulse_us <= 10000 µs, got [" +
                  num(m.min_pulse_us) + ", " + num(m.max_pulse_us) + "]");
  if (!(m.neutral_us >= m.min_pulse_us && m.neutral_us <= m.max_pulse_us))
    throwBadInput("ServoPulseMapping.neutral_us " + num(m.neutral_us) + " µs is outside [" +
                  num(m.min_pulse_us) + ", " + num(m.max_pulse_us) + "] µs");
  if (!(m.us_per_deg > 0 && std::isfinite(m.us_per_deg)))
    throwBadInput("ServoPulseMapping.us_per_deg must be > 0, got " + num(m.us_per_deg));
}

/// The motor joints in joint order, with pins, directions and limits; checks that each
/// joint's range maps into the servo's pulse range.
std::vector<ServoChannel> selectServos(const design::RobotSpec& robot,
                                       const ServoProgramOptions& o) {
  std::vector<ServoChannel> servos;
  std::set<std::string> used_directions;
  for (size_t i = 1; i < robot.links.size(); ++i) {
    const design::SkeletonLink& l = robot.links[i];
    if (!l.motor) continue;
    ServoChannel c;
    c.joint = l.joint_name;
    c.link = static_cast<int>(i);
    c.joint_index = static_cast<int>(i) - 1;
    c.lower_rad = l.lower_rad;
    c.upper_rad = l.upper_rad;
    if (auto it = o.direction.find(l.joint_name); it != o.direction.end()) {
      if (it->second != 1 && it->second != -1)
        throwBadInput("ServoProgramOptions.direction[\"" + l.joint_name +
                      "\"] must be +1 or -1, got " + std::to_string(it->second));
      c.direction = it->second;
      used_directions.insert(it->first);
    }
    if (!(c.lower_rad <= 0 && c.upper_rad >= 0 && c.lower_rad < c.upper_rad))
      throwBadInput("motor joint '" + c.joint + "': limits [" + num(c.lower_rad) + ", " +
                    num(c.upper_rad) + "] rad must contain the rest angle 0");
    const double p_lo = servoPulseUs(o.mapping, c.lower_rad, c.direction);
    const double p_hi = servoPulseUs(o.mapping, c.upper_rad, c.direction);
    const double tol = 1e-9;
    if (std::min(p_lo, p_hi) < o.mapping.min_pulse_us - tol ||
        std::max(p_lo, p_hi) > o.mapping.max_pulse_us + tol)
      throwBadInput("motor joint '" + c.joint + "': its limits [" + num(c.lower_rad * kRadToDeg) +
                    ", " + num(c.upper_rad * kRadToDeg) + "] deg need pulses [" +
                    num(std::min(p_lo, p_hi)) + ", " + num(std::max(p_lo, p_hi)) +
                    "] µs, outside the servo's [" + num(o.mapping.min_pulse_us) + ", " +
                    num(o.mapping.max_pulse_us) +
                    "] µs; narrow the joint limits or change the pulse mapping");
    servos.push_back(c);
  }
  for (const auto& [name, sign] : o.direction)
    if (!used_directions.count(name))
      throwBadInput("ServoProgramOptions.direction names '" + name + "', not a motor joint of " +
                    robot.name);
  if (servos.empty()) throwBadInput("robot " + robot.name + " has no motor joints");
  return servos;
}

/// Pins from the options, or 2, 3, ... when none are given.
void assignPins(std::vector<ServoChannel>& servos, const std::vector<int>& pins) {
  if (!pins.empty() && pins.size() != servos.size())
    throwBadInput("ServoProgramOptions.pins has " + std::to_string(pins.size()) + " pins for " +
                  std::to_string(servos.size()) + " servos");
  std::set<int> seen;
  for (size_t s = 0; s < servos.size(); ++s) {
    const int pin = pins.empty() ? static_cast<int>(s) + 2 : pins[s];
    if (pin < 2)
      throwBadInput("ServoProgramOptions.pins: pin " + std::to_string(pin) + " for joint '" +
                    servos[s].joint + "' must be >= 2 (0 and 1 are the serial port)");
    if (!seen.insert(pin).second)
      throwBadInput("ServoProgramOptions.pins: pin " + std::to_string(pin) +
                    " used twice (joint '" + servos[s].joint + "')");
    servos[s].pin = pin;
  }
}

void validateSeries(const std::vector<double>& t_s, const std::vector<VecX>& q, int joints) {
  if (t_s.size() < 2) throwBadInput("servo program: need at least 2 time samples");
  if (q.size() != t_s.size())
    throwBadInput("servo program: " + std::to_string(q.size()) + " joint-angle vectors for " +
                  std::to_string(t_s.size()) + " time samples");
  for (size_t k = 0; k < t_s.size(); ++k) {
    if (!std::isfinite(t_s[k]))
      throwBadInput("servo program: t_s[" + std::to_string(k) + "] is not finite");
    if (k > 0 && !(t_s[k] > t_s[k - 1]))
      throwBadInput("servo program: t_s must increase strictly; t_s[" + std::to_string(k) +
                    "] = " + num(t_s[k]) + " s after " + num(t_s[k - 1]) + " s");
    if (q[k].size() != joints)
      throwBadInput("servo program: sample " + std::to_string(k) + " has " +
                    std::to_string(q[k].size()) + " joint angles, the robot has " +
                    std::to_string(joints) + " joints");
    if (!q[k].allFinite())
      throwBadInput("servo program: sample " + std::to_string(k) + " has a non-finite angle");
  }
}

/// Frame times t0 + k / rate covering [t0, t_end] (periodic: [t0, t_end)).
std::vector<double> frameTimes(const std::vector<double>& t_s, double rate, bool periodic) {
  const double t0 = t_s.front(), span = t_s.back() - t_s.front();
  const double eps = 1e-9;
  const long n = periodic ? static_cast<long>(std::ceil(span * rate - eps))
                          : static_cast<long>(std::floor(span * rate + eps)) + 1;
  std::vector<double> times(static_cast<size_t>(std::max(n, 1L)));
  for (size_t k = 0; k < times.size(); ++k) times[k] = t0 + static_cast<double>(k) / rate;
  return times;
}

/// #frames by #servos targets (rad): the input series linearly interpolated at `times`.
MatX interpolateTargets(const std::vector<double>& t_s, const std::vector<VecX>& q,
                        const std::vector<double>& times, const std::vector<ServoChannel>& servos) {
  MatX target(static_cast<Eigen::Index>(times.size()), static_cast<Eigen::Index>(servos.size()));
  size_t i = 0;  // t_s[i] <= t < t_s[i + 1]
  for (size_t k = 0; k < times.size(); ++k) {
    const double t = std::min(times[k], t_s.back());
    while (i + 2 < t_s.size() && t_s[i + 1] <= t) ++i;
    const double w = std::clamp((t - t_s[i]) / (t_s[i + 1] - t_s[i]), 0.0, 1.0);
    for (size_t s = 0; s < servos.size(); ++s) {
      const int j = servos[s].joint_index;
      target(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(s)) =
          (1 - w) * q[i][j] + w * q[i + 1][j];
    }
  }
  return target;
}

/// Clamps the targets to the joint limits and limits each frame's move to `max_step`;
/// returns the commands (rad) and fills the counts and lags of `servos`.
MatX limitTargets(const MatX& target, double max_step, std::vector<ServoChannel>& servos) {
  MatX cmd(target.rows(), target.cols());
  const double step_tol = max_step * 1e-9 + 1e-12;
  for (Eigen::Index s = 0; s < target.cols(); ++s) {
    ServoChannel& c = servos[static_cast<size_t>(s)];
    for (Eigen::Index k = 0; k < target.rows(); ++k) {
      const double raw = target(k, s);
      const double want = std::clamp(raw, c.lower_rad, c.upper_rad);
      if (want != raw) ++c.clamped_frames;
      if (k == 0) {
        cmd(k, s) = want;
        continue;
      }
      const double move = want - cmd(k - 1, s);
      if (std::abs(move) > max_step + step_tol) ++c.limited_frames;
      cmd(k, s) = cmd(k - 1, s) + std::clamp(move, -max_step, max_step);
      c.max_lag_rad = std::max(c.max_lag_rad, std::abs(cmd(k, s) - want));
    }
    c.loop_step_rad = std::abs(cmd(0, s) - cmd(target.rows() - 1, s));
    c.loop_step_limited = c.loop_step_rad > max_step + step_tol;
  }
  return cmd;
}

}  // namespace

int ServoProgram::limitedFrames() const {
  int n = 0;
  for (const auto& s : servos) n += s.limited_frames;
  return n;
}

int ServoProgram::clampedFrames() const {
  int n = 0;
  for (const auto& s : servos) n += s.clamped_frames;
  return n;
}

double servoPulseUs(const ServoPulseMapping& m, double angle_rad, int direction) {
  return m.neutral_us + direction * m.us_per_deg * angle_rad * kRadToDeg;
}

ServoProgram makeServoProgram(const design::RobotSpec& robot, const std::vector<double>& t_s,
                              const std::vector<VecX>& joint_angles_rad,
                              const ServoProgramOptions& options) {
  validateOptions(options);
  ServoProgram p;
  p.robot = robot.name;
  p.servo_model = robot.motor.model;
  p.frame_rate_hz = options.frame_rate_hz;
  p.mapping = options.mapping;
  p.periodic = options.periodic;
  p.max_speed_rad_s = robot.motor.max_speed_rad_s * options.speed_fraction;
  p.max_step_rad = p.max_speed_rad_s / options.frame_rate_hz;
  if (!(p.max_step_rad > 0))
    throwBadInput("robot " + robot.name + ": motor.max_speed_rad_s must be > 0");

  p.servos = selectServos(robot, options);
  assignPins(p.servos, options.pins);
  validateSeries(t_s, joint_angles_rad, static_cast<int>(robot.links.size()) - 1);

  p.time_s = frameTimes(t_s, options.frame_rate_hz, options.periodic);
  const MatX target = interpolateTargets(t_s, joint_angles_rad, p.time_s, p.servos);
  const MatX cmd = limitTargets(target, p.max_step_rad, p.servos);

  p.angle_deg = cmd * kRadToDeg;
  p.pulse_us.resize(cmd.rows(), cmd.cols());
  for (Eigen::Index s = 0; s < cmd.cols(); ++s)
    for (Eigen::Index k = 0; k < cmd.rows(); ++k)
      p.pulse_us(k, s) = static_cast<int>(std::lround(
          servoPulseUs(p.mapping, cmd(k, s), p.servos[static_cast<size_t>(s)].direction)));
  return p;
}

std::string servoProgramCsv(const ServoProgram& p) {
  std::string out = "time_s";
  for (const auto& s : p.servos) out += "," + s.joint + "_deg";
  for (const auto& s : p.servos) out += "," + s.joint + "_us";
  out += "\n";
  for (int k = 0; k < p.frames(); ++k) {
    out += num(p.time_s[static_cast<size_t>(k)], "%.6f");
    for (int s = 0; s < p.numServos(); ++s) {
      out += ',';
      out += num(p.angle_deg(k, s), "%.4f");
    }
    for (int s = 0; s < p.numServos(); ++s) {
      out += ',';
      out += std::to_string(p.pulse_us(k, s));
    }
    out += "\n";
  }
  return out;
}

std::string servoProgramJson(const ServoProgram& p) {
  using nlohmann::json;
  json servos = json::array();
  for (size_t s = 0; s < p.servos.size(); ++s) {
    const ServoChannel& c = p.servos[s];
    servos.push_back({{"index", s},
                      {"joint", c.joint},
                      {"link", c.link},
                      {"pin", c.pin},
                      {"direction", c.direction},
                      {"lower_deg", c.lower_rad * kRadToDeg},
                      {"upper_deg", c.upper_rad * kRadToDeg},
                      {"limited_frames", c.limited_frames},
                      {"clamped_frames", c.clamped_frames},
                      {"max_lag_deg", c.max_lag_rad * kRadToDeg},
                      {"loop_step_deg", c.loop_step_rad * kRadToDeg},
                      {"loop_step_limited", c.loop_step_limited}});
  }
  const double start = p.time_s.empty() ? 0.0 : p.time_s.front();
  json j = {
      {"robot", p.robot},
      {"servo_model", p.servo_model},
      {"frame_rate_hz", p.frame_rate_hz},
      {"frame_period_s", 1.0 / p.frame_rate_hz},
      {"frames", p.frames()},
      {"start_time_s", start},
      {"duration_s", p.frames() / p.frame_rate_hz},
      {"periodic", p.periodic},
      {"mapping",
       {{"formula", "pulse_us = neutral_us + direction * us_per_deg * angle_deg"},
        {"neutral_us", p.mapping.neutral_us},
        {"us_per_deg", p.mapping.us_per_deg},
        {"min_pulse_us", p.mapping.min_pulse_us},
        {"max_pulse_us", p.mapping.max_pulse_us}}},
      {"speed_limit",
       {{"max_speed_rad_s", p.max_speed_rad_s}, {"max_step_deg", p.max_step_rad * kRadToDeg}}},
      {"limited_frames", p.limitedFrames()},
      {"clamped_frames", p.clampedFrames()},
      {"servos", servos}};
  return j.dump(2) + "\n";
}

void writeServoProgramCsv(const std::filesystem::path& path, const ServoProgram& program) {
  io::writeFileAtomic(path, servoProgramCsv(program));
}

void writeServoProgramJson(const std::filesystem::path& path, const ServoProgram& program) {
  io::writeFileAtomic(path, servoProgramJson(program));
}

}  // namespace skinbot::motion
