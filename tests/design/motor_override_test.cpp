// [[motor_override]] in a robot file: one joint's motor limit reaches the physics model; bad
// tables name the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "design/robot_spec.h"

namespace skinbot::design {
namespace {
namespace fs = std::filesystem;

/// The committed beetle's robot file (paths made absolute) with `extra` appended.
fs::path beetleWith(const std::string& name, const std::string& extra) {
  const fs::path src = dataDir() / "robots" / "beetle";
  const fs::path dir = fs::path(testing::TempDir()) / ("skinbot_motor_override_" + name);
  fs::create_directories(dir);
  std::ifstream in(src / "robot.toml");
  std::ofstream out(dir / "robot.toml");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("mesh = ", 0) == 0) line = "mesh = \"" + (src / "body.obj").string() + "\"";
    if (line.rfind("shape = ", 0) == 0) line = "shape = \"" + (src / "shape.toml").string() + "\"";
    out << line << "\n";
  }
  out << extra;
  return dir / "robot.toml";
}

std::string loadError(const fs::path& f) {
  try {
    loadRobot(f, false);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(MotorOverride, OneJointGetsItsOwnLimitInTheModel) {
  const RobotSpec r = loadRobot(beetleWith("ok", "[[motor_override]]\njoint = \"front_left_knee\"\n"
                                                 "torque_limit_nm = 0.2\n"),
                                false);
  const auto m = toMultibodyModel(r);
  int overridden = 0;
  for (int k = 1; k < m.numLinks(); ++k) {
    if (m.links[k].joint_name == "front_left_knee") {
      EXPECT_DOUBLE_EQ(m.links[k].torque_limit_nm, 0.2);
      ++overridden;
    } else {
      EXPECT_DOUBLE_EQ(m.links[k].torque_limit_nm, r.motor.torque_limit_nm)
          << m.links[k].joint_name;
    }
  }
  EXPECT_EQ(overridden, 1);
}

TEST(MotorOverride, BadTablesNameTheKey) {
  const std::string unknown = loadError(
      beetleWith("unknown", "[[motor_override]]\njoint = \"front_left_elbow\"\ntorque_limit_nm = 1\n"));
  EXPECT_NE(unknown.find("motor_override"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("front_left_elbow"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("front_left_knee"), std::string::npos) << "lists the joints: " << unknown;
  const std::string twice = loadError(beetleWith(
      "twice", "[[motor_override]]\njoint = \"rear_right_ankle\"\ntorque_limit_nm = 1\n"
               "[[motor_override]]\njoint = \"rear_right_ankle\"\ntorque_limit_nm = 2\n"));
  EXPECT_NE(twice.find("twice"), std::string::npos) << twice;
  const std::string range = loadError(
      beetleWith("range", "[[motor_override]]\njoint = \"rear_right_ankle\"\ntorque_limit_nm = -1\n"));
  EXPECT_NE(range.find("torque_limit_nm"), std::string::npos) << range;
  const std::string key = loadError(beetleWith(
      "key", "[[motor_override]]\njoint = \"rear_right_ankle\"\ntorque_limit_nm = 1\nstall = 2\n"));
  EXPECT_NE(key.find("stall"), std::string::npos) << key;
}

}  // namespace
}  // namespace skinbot::design
