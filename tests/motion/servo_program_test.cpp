#include "motion/servo_program.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/atomic_file.h"

using namespace skinbot;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180;

/// Torso, a motor hip (±60°), a passive joint and a motor knee (±90°): 3 joints, 2 servos.
design::RobotSpec tinyRobot() {
  design::RobotSpec r;
  r.name = "tiny";
  r.motor.max_speed_rad_s = 7.5;
  design::SkeletonLink torso;
  torso.name = "torso";
  r.links.push_back(torso);
  auto joint = [&](const std::string& name, bool motor, double limit_deg, int parent) {
    design::SkeletonLink l;
    l.name = name + "_link";
    l.joint_name = name;
    l.parent = parent;
    l.motor = motor;
    l.lower_rad = -limit_deg * kDeg;
    l.upper_rad = limit_deg * kDeg;
    r.links.push_back(l);
  };
  joint("hip", true, 60, 0);
  joint("passive", false, 30, 1);
  joint("knee", true, 90, 2);
  return r;
}

/// Samples of f(t) for every joint (the passive one gets 0) at t0 + i * dt, i < n.
void sample(double dt, int n, const std::function<VecX(double)>& f, std::vector<double>& t,
            std::vector<VecX>& q) {
  t.clear();
  q.clear();
  for (int i = 0; i < n; ++i) {
    t.push_back(i * dt);
    q.push_back(f(i * dt));
  }
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ServoProgram, PicksTheMotorJointsInJointOrder) {
  const design::RobotSpec r = tinyRobot();
  std::vector<double> t;
  std::vector<VecX> q;
  sample(
      0.005, 201, [](double) { return VecX::Zero(3).eval(); }, t, q);
  const motion::ServoProgram p = motion::makeServoProgram(r, t, q);
  ASSERT_EQ(p.numServos(), 2);
  EXPECT_EQ(p.servos[0].joint, "hip");
  EXPECT_EQ(p.servos[0].joint_index, 0);
  EXPECT_EQ(p.servos[1].joint, "knee");
  EXPECT_EQ(p.servos[1].joint_index, 2);  // the passive joint 1 is skipped
  EXPECT_EQ(p.servos[0].pin, 2);          // default pins from 2 upward
  EXPECT_EQ(p.servos[1].pin, 3);
  EXPECT_EQ(p.frames(), 51);                                // [0, 1] s at 50 Hz, both ends
  EXPECT_EQ((p.pulse_us.array() == 1500).count(), 2 * 51);  // rest angle 0 -> neutral pulse
}

// A 1 Hz sine sampled at 5 ms and resampled to 50 Hz: the frames lie on samples, so they
// reproduce the sine to rounding; sampled at 7 ms (frames between samples) the error stays
// within linear interpolation's bound h^2/8 max|f''|.
TEST(ServoProgram, ResamplingReproducesASine) {
  const design::RobotSpec r = tinyRobot();
  const double amp = 0.5;  // rad; peak speed 2 pi 0.5 = 3.1 rad/s, below the servo's 7.5
  auto sine = [&](double t) {
    VecX q = VecX::Zero(3);
    q[0] = amp * std::sin(2 * kPi * t);
    q[2] = -amp * std::cos(2 * kPi * t);
    return q;
  };
  for (double dt : {0.005, 0.007}) {
    std::vector<double> t;
    std::vector<VecX> q;
    sample(dt, static_cast<int>(2.0 / dt) + 1, sine, t, q);
    const motion::ServoProgram p = motion::makeServoProgram(r, t, q);
    const double bound = dt == 0.005 ? 1e-12 : dt * dt / 8 * amp * 4 * kPi * kPi;
    EXPECT_EQ(p.frames(), static_cast<int>(std::floor(t.back() * 50 + 1e-9)) + 1);
    double worst = 0;
    for (int k = 0; k < p.frames(); ++k) {
      const double tk = p.time_s[k];
      EXPECT_NEAR(tk, k * 0.02, 1e-12);
      const VecX want = sine(tk);
      worst = std::max(worst, std::abs(p.angle_deg(k, 0) * kDeg - want[0]));
      worst = std::max(worst, std::abs(p.angle_deg(k, 1) * kDeg - want[2]));
      EXPECT_LE(std::abs(p.pulse_us(k, 0) - (1500 + 2000.0 / kPi * want[0])),
                0.5 + 2000.0 / kPi * bound);
    }
    EXPECT_LE(worst, bound) << "dt " << dt;
    if (dt == 0.007) EXPECT_GT(worst, bound / 100) << "frames between samples must interpolate";
    EXPECT_EQ(p.limitedFrames(), 0);
    EXPECT_EQ(p.clampedFrames(), 0);
  }
}

// A 1 rad step: the program ramps at exactly max_speed x 20 ms per frame, and every frame that
// could not reach the target is counted.
TEST(ServoProgram, StepLagsAtExactlyTheMaxSpeed) {
  const design::RobotSpec r = tinyRobot();
  for (double fraction : {1.0, 0.5}) {
    motion::ServoProgramOptions o;
    o.speed_fraction = fraction;
    std::vector<double> t;
    std::vector<VecX> q;
    sample(
        0.005, 401,
        [](double tt) {
          VecX v = VecX::Zero(3);
          v[0] = tt > 0.5075 ? 1.0 : 0.0;  // between samples 101 and 102
          return v;
        },
        t, q);
    const motion::ServoProgram p = motion::makeServoProgram(r, t, q, o);
    const double step = 7.5 * fraction * 0.02;
    EXPECT_NEAR(p.max_step_rad, step, 1e-15);
    const int first = 26;  // t = 0.52 s, the first frame past the step
    const int ramp = static_cast<int>(std::ceil(1.0 / step - 1e-9));
    for (int k = 1; k < p.frames(); ++k) {
      const double move = (p.angle_deg(k, 0) - p.angle_deg(k - 1, 0)) * kDeg;
      if (k < first || k >= first + ramp) {
        EXPECT_NEAR(move, 0.0, 1e-12) << "frame " << k;
      } else if (k < first + ramp - 1) {
        EXPECT_NEAR(move, step, 1e-12) << "frame " << k;  // moving at the limit
      } else {
        EXPECT_LE(move, step + 1e-12);  // the last move reaches the target
        EXPECT_NEAR(p.angle_deg(k, 0) * kDeg, 1.0, 1e-12);
      }
    }
    EXPECT_EQ(p.servos[0].limited_frames, ramp - 1) << "fraction " << fraction;
    EXPECT_EQ(p.servos[1].limited_frames, 0);
    EXPECT_NEAR(p.servos[0].max_lag_rad, 1.0 - step, 1e-12);
    EXPECT_EQ(p.limitedFrames(), ramp - 1);
  }
}

// A move of exactly one step per frame is at the limit, not beyond it: not counted.
TEST(ServoProgram, AMoveOfExactlyOneStepIsNotLimited) {
  const design::RobotSpec r = tinyRobot();
  const double step = 7.5 / 50;
  std::vector<double> t;
  std::vector<VecX> q;
  sample(
      0.005, 201,
      [&](double tt) {
        VecX v = VecX::Zero(3);
        v[0] = tt > 0.5025 ? 2 * step : 0.0;  // two steps' worth at frame 26
        v[2] = tt > 0.5025 ? step : 0.0;      // exactly one step
        return v;
      },
      t, q);
  const motion::ServoProgram p = motion::makeServoProgram(r, t, q);
  EXPECT_EQ(p.servos[0].limited_frames, 1);  // frame 26 lags, frame 27 moves exactly a step
  EXPECT_EQ(p.servos[1].limited_frames, 0);
  EXPECT_NEAR(p.angle_deg(27, 0) * kDeg, 2 * step, 1e-12);
  EXPECT_NEAR(p.angle_deg(26, 1) * kDeg, step, 1e-12);
}

TEST(ServoProgram, PulseMappingDefaults) {
  const motion::ServoPulseMapping m;
  EXPECT_DOUBLE_EQ(motion::servoPulseUs(m, 0.0, 1), 1500.0);
  EXPECT_NEAR(motion::servoPulseUs(m, kPi / 2, 1), 2500.0, 1e-9);
  EXPECT_NEAR(motion::servoPulseUs(m, -kPi / 2, 1), 500.0, 1e-9);
  EXPECT_NEAR(motion::servoPulseUs(m, kPi / 2, -1), 500.0, 1e-9);
  EXPECT_NEAR(motion::servoPulseUs(m, kDeg, 1) - 1500.0, 2000.0 / 180, 1e-9);

  // The knee swept over its whole ±90° range reaches both pulse ends; direction -1 mirrors.
  const design::RobotSpec r = tinyRobot();
  std::vector<double> t;
  std::vector<VecX> q;
  sample(
      0.02, 3,
      [](double tt) {
        VecX v = VecX::Zero(3);
        v[2] = tt < 0.01 ? -kPi / 2 : tt < 0.03 ? 0.0 : kPi / 2;
        return v;
      },
      t, q);
  motion::ServoProgramOptions o;
  o.speed_fraction = 1.0;
  o.direction["knee"] = -1;
  design::RobotSpec fast = r;
  fast.motor.max_speed_rad_s = 100;  // no speed limiting here
  const motion::ServoProgram p = motion::makeServoProgram(fast, t, q, o);
  ASSERT_EQ(p.frames(), 3);
  EXPECT_EQ(p.pulse_us(0, 1), 2500);  // -90°, mirrored
  EXPECT_EQ(p.pulse_us(1, 1), 1500);
  EXPECT_EQ(p.pulse_us(2, 1), 500);
  EXPECT_EQ(p.servos[1].direction, -1);
}

TEST(ServoProgram, ClampsToTheJointLimitsAndCountsIt) {
  const design::RobotSpec r = tinyRobot();
  std::vector<double> t;
  std::vector<VecX> q;
  // The hip (±60°) is asked for 70° from t = 0.4 s to 0.6 s, slowly enough for the servo.
  sample(
      0.005, 201,
      [](double tt) {
        VecX v = VecX::Zero(3);
        v[0] = (tt > 0.3975 && tt < 0.6025 ? 70.0 : 55.0) * kDeg;  // samples 80..120
        return v;
      },
      t, q);
  const motion::ServoProgram p = motion::makeServoProgram(r, t, q);
  int above = 0;
  for (int k = 0; k < p.frames(); ++k) {
    EXPECT_LE(p.angle_deg(k, 0), 60.0 + 1e-12);
    above += p.time_s[k] >= 0.4 - 1e-12 && p.time_s[k] <= 0.6 + 1e-12;
  }
  EXPECT_EQ(p.servos[0].clamped_frames, above);
  EXPECT_EQ(above, 11);
  EXPECT_EQ(p.servos[0].limited_frames, 0);  // 55° -> 60° is one frame's move
  EXPECT_NEAR(p.angle_deg(25, 0), 60.0, 1e-12);
  EXPECT_EQ(p.pulse_us(25, 0), static_cast<int>(std::lround(1500 + 60 * 2000.0 / 180)));
}

TEST(ServoProgram, PeriodicInputDropsTheRepeatedEndFrame) {
  const design::RobotSpec r = tinyRobot();
  std::vector<double> t;
  std::vector<VecX> q;
  sample(
      0.005, 201,
      [](double tt) {
        VecX v = VecX::Zero(3);
        v[0] = 0.3 * std::sin(2 * kPi * tt);
        return v;
      },
      t, q);
  motion::ServoProgramOptions o;
  o.periodic = true;
  const motion::ServoProgram p = motion::makeServoProgram(r, t, q, o);
  EXPECT_EQ(p.frames(), 50);  // [0, 1) s
  EXPECT_NEAR(p.time_s.back(), 0.98, 1e-12);
  EXPECT_FALSE(p.servos[0].loop_step_limited);
  EXPECT_NEAR(p.servos[0].loop_step_rad, 0.3 * std::sin(2 * kPi * 0.02), 1e-9);
}

TEST(ServoProgram, ErrorsNameWhatIsWrong) {
  const design::RobotSpec r = tinyRobot();
  std::vector<double> t;
  std::vector<VecX> q;
  sample(
      0.005, 11, [](double) { return VecX::Zero(3).eval(); }, t, q);

  design::RobotSpec wide = r;
  wide.links[3].lower_rad = -100 * kDeg;  // needs 1500 - 1111 = 389 µs
  std::string m = errorOf([&] { motion::makeServoProgram(wide, t, q); });
  EXPECT_NE(m.find("'knee'"), std::string::npos) << m;
  EXPECT_NE(m.find("500"), std::string::npos) << m;
  EXPECT_EQ(m.find("'hip'"), std::string::npos) << m;

  motion::ServoProgramOptions o;
  o.direction["elbow"] = -1;
  m = errorOf([&] { motion::makeServoProgram(r, t, q, o); });
  EXPECT_NE(m.find("'elbow'"), std::string::npos) << m;
  o.direction = {{"hip", 2}};
  m = errorOf([&] { motion::makeServoProgram(r, t, q, o); });
  EXPECT_NE(m.find("hip"), std::string::npos) << m;

  std::vector<VecX> short_q = q;
  short_q[4] = VecX::Zero(2);
  m = errorOf([&] { motion::makeServoProgram(r, t, short_q); });
  EXPECT_NE(m.find("sample 4"), std::string::npos) << m;

  std::vector<double> back = t;
  back[7] = back[6];
  m = errorOf([&] { motion::makeServoProgram(r, back, q); });
  EXPECT_NE(m.find("t_s[7]"), std::string::npos) << m;

  motion::ServoProgramOptions pins;
  pins.pins = {5, 5};
  m = errorOf([&] { motion::makeServoProgram(r, t, q, pins); });
  EXPECT_NE(m.find("'knee'"), std::string::npos) << m;
  pins.pins = {1, 5};
  m = errorOf([&] { motion::makeServoProgram(r, t, q, pins); });
  EXPECT_NE(m.find("'hip'"), std::string::npos) << m;

  motion::ServoProgramOptions rate;
  rate.frame_rate_hz = 0;
  m = errorOf([&] { motion::makeServoProgram(r, t, q, rate); });
  EXPECT_NE(m.find("frame_rate_hz"), std::string::npos) << m;
}

TEST(ServoProgram, WritesCsvAndJsonAtomically) {
  const design::RobotSpec r = tinyRobot();
  std::vector<double> t;
  std::vector<VecX> q;
  sample(
      0.005, 201,
      [](double tt) {
        VecX v = VecX::Zero(3);
        v[0] = tt > 0.5025 ? 1.0 : 0.0;  // a step: limited frames to report
        v[2] = 0.2 * std::sin(2 * kPi * tt);
        return v;
      },
      t, q);
  motion::ServoProgramOptions o;
  o.pins = {7, 9};
  const motion::ServoProgram p = motion::makeServoProgram(r, t, q, o);
  const fs::path dir =
      fs::temp_directory_path() / ("skinbot_servo_program_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  motion::writeServoProgramCsv(dir / "servo_program.csv", p);
  motion::writeServoProgramJson(dir / "servo_program.json", p);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos);
  }
  EXPECT_EQ(files, 2);

  std::istringstream csv(io::readFile(dir / "servo_program.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "time_s,hip_deg,knee_deg,hip_us,knee_us");
  int rows = 0;
  while (std::getline(csv, line)) {
    std::istringstream f(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(f, cell, ',')) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 5u);
    EXPECT_NEAR(v[0], p.time_s[rows], 1e-6);
    EXPECT_NEAR(v[3], 1500 + v[1] * 2000.0 / 180, 0.5 + 1e-3);  // mapping holds per row
    ++rows;
  }
  EXPECT_EQ(rows, p.frames());

  const auto j = nlohmann::json::parse(io::readFile(dir / "servo_program.json"));
  EXPECT_EQ(j["robot"], "tiny");
  EXPECT_EQ(j["frames"], p.frames());
  EXPECT_DOUBLE_EQ(j["frame_rate_hz"].get<double>(), 50.0);
  EXPECT_DOUBLE_EQ(j["mapping"]["neutral_us"].get<double>(), 1500.0);
  ASSERT_EQ(j["servos"].size(), 2u);
  EXPECT_EQ(j["servos"][0]["joint"], "hip");
  EXPECT_EQ(j["servos"][0]["pin"], 7);
  EXPECT_EQ(j["servos"][1]["pin"], 9);
  EXPECT_GT(j["servos"][0]["limited_frames"].get<int>(), 0);
  EXPECT_EQ(j["servos"][0]["limited_frames"].get<int>(), p.servos[0].limited_frames);
  EXPECT_EQ(j["limited_frames"].get<int>(), p.limitedFrames());
  fs::remove_all(dir);
}
