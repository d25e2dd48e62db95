#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "design/robot_spec.h"
#include "motion/gait_synthesis.h"
#include "pipeline/scenario.h"

namespace skinbot::pipeline {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

/// A fresh directory for one test.
fs::path freshDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("skinbot_scenario_motion_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

const std::string kHead = "[scenario]\nname = \"m\"\nrobot = \"beetle\"\n";

std::string loadError(const fs::path& file) {
  try {
    loadScenario(file);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    return e.what();
  }
  return "";
}

TEST(ScenarioMotion, TheExamplesStillLoad) {
  for (const auto& e : fs::directory_iterator(fs::path(SKINBOT_SOURCE_DIR) / "examples")) {
    if (e.path().extension() != ".toml") continue;
    const Scenario s = loadScenario(e.path());
    EXPECT_FALSE(s.motion.gait.empty()) << e.path();
    EXPECT_EQ(s.motion.source, e.path().string());
    EXPECT_DOUBLE_EQ(s.planner.spacetime.torque, 1e-2);
  }
}

TEST(ScenarioMotion, MotionAndPlannerKeysAreRead) {
  const fs::path d = freshDir("keys");
  write(d / "s.toml", kHead +
                          "[motion]\ngait = \"pace\"\nspeed_m_s = 0.1\ncycle_s = 1.0\n"
                          "[planner.spacetime_weights]\ncom = 3.0\n"
                          "[planner.frame_weights]\nfollow = 20.0\n");
  const Scenario s = loadScenario(d / "s.toml");
  EXPECT_EQ(s.motion.gait, "pace");
  EXPECT_DOUBLE_EQ(s.motion.stride_m, 0.1);
  EXPECT_DOUBLE_EQ(s.planner.spacetime.com, 3.0);
  EXPECT_DOUBLE_EQ(s.planner.frame.follow, 20.0);
  write(d / "bad.toml", kHead + "[planner]\nspacetime_weight = 1\n");
  EXPECT_THAT(loadError(d / "bad.toml"), HasSubstr("key 'planner.spacetime_weight'"));
  write(d / "neg.toml", kHead + "[motion]\nspeed_m_s = -0.05\n");
  const std::string neg = loadError(d / "neg.toml");
  EXPECT_THAT(neg, HasSubstr((d / "neg.toml").string()));
  EXPECT_THAT(neg, HasSubstr("key 'motion.speed_m_s'"));
}

TEST(ScenarioMotion, ACsvWithAWrongJointNameNamesTheKey) {
  const fs::path d = freshDir("bad_csv");
  write(d / "t.csv", "time_s,front_left_knee,no_such_joint\n0,0,0\n1,0.1,0\n");
  write(d / "s.toml", kHead + "[motion]\ngait = \"stand\"\ntargets_csv = \"t.csv\"\n");
  const std::string e = loadError(d / "s.toml");
  EXPECT_THAT(e, HasSubstr("key 'motion.targets_csv'"));
  EXPECT_THAT(e, HasSubstr("no_such_joint"));
  write(d / "missing.toml", kHead + "[motion]\ntargets_csv = \"nope.csv\"\n");
  EXPECT_THAT(loadError(d / "missing.toml"), HasSubstr("key 'motion.targets_csv'"));
}

TEST(ScenarioMotion, ACsvIsSampledAtEveryFrame) {
  const fs::path d = freshDir("csv");
  write(d / "t.csv", "time_s,front_left_knee\n0,0\n0.5,0.5\n");
  write(d / "s.toml", kHead + "[motion]\ntargets_csv = \"t.csv\"\ntimestep_s = 0.01\n");
  const Scenario s = loadScenario(d / "s.toml");
  EXPECT_EQ(s.motion.gait, "csv");
  EXPECT_DOUBLE_EQ(s.motion.duration_s, 0.5);  // the CSV's length
  ASSERT_EQ(s.motion.targets_rad.size(), 51u);
  const design::RobotSpec robot = design::loadRobot(s.robot_file, false);
  int knee = -1, j = 0;
  for (const auto& l : robot.links) {
    if (l.parent < 0) continue;
    if (l.joint_name == "front_left_knee") knee = j;
    ++j;
  }
  ASSERT_GE(knee, 0);
  for (int i = 0; i <= 50; ++i) EXPECT_NEAR(s.motion.targets_rad[i][knee], i * 0.01, 1e-12);
  const motion::GaitPlan plan = motion::synthesizeGait(s.motion, robot);
  EXPECT_EQ(plan.gait, "csv");
  EXPECT_EQ(plan.frames, 51);
  ASSERT_EQ(plan.joint_targets_rad.size(), 51u);
  EXPECT_NEAR(plan.joint_targets_rad[25][knee], 0.25, 1e-12);
  for (const auto& f : plan.feet)
    for (char st : f.stance) EXPECT_TRUE(st);
}

/// Exit status and output (stdout + stderr) of `skinbot ARGS`.
std::pair<int, std::string> runSkinbot(const std::string& args) {
  FILE* p = popen((std::string(SKINBOT_BINARY) + " " + args + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

TEST(ScenarioMotion, BadMotionInputExitsTwoNamingTheKeyAndWritesNothing) {
  const fs::path d = freshDir("cli");
  write(d / "t.csv", "time_s,front_left_knee,no_such_joint\n0,0,0\n");
  const std::pair<const char*, const char*> cases[] = {
      {"speed_m_s = -0.1\n", "motion.speed_m_s"},
      {"duty_factor = 1.0\n", "motion.duty_factor"},
      {"gait = \"stand\"\ntargets_csv = \"t.csv\"\n", "motion.targets_csv"}};
  for (const auto& [keys, key] : cases) {
    write(d / "s.toml", kHead + "[motion]\n" + keys);
    const auto [code, out] =
        runSkinbot("simulate " + (d / "s.toml").string() + " --out " + (d / "out").string());
    EXPECT_EQ(code, 2) << out;
    EXPECT_THAT(out, HasSubstr(std::string("key '") + key + "'"));
    EXPECT_FALSE(fs::exists(d / "out")) << key;
  }
}

}  // namespace
}  // namespace skinbot::pipeline
