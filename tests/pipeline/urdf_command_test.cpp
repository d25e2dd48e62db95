// `skinbot urdf` (src/pipeline/urdf_command.cpp) writes the skeleton of a built-in robot, with
// its parts and servos as meshes when written to a file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "pipeline/cli_short_names.h"
#include "pipeline/cli_util.h"

namespace fs = std::filesystem;

TEST(Cli, UrdfCommandWritesTheSkeleton) {
  const fs::path d = freshDir("urdf");
  const Result r = run("urdf lizard --out " + (d / "lizard.urdf").string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(d / "lizard.urdf");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string u = ss.str();
  size_t joints = 0;
  for (size_t p = u.find("<joint "); p != std::string::npos; p = u.find("<joint ", p + 1)) ++joints;
  EXPECT_EQ(joints, 17u);
  // The parts and servos as visual meshes beside the file, one servo per joint.
  size_t visuals = 0, servos = 0;
  for (size_t p = u.find("<visual>"); p != std::string::npos; p = u.find("<visual>", p + 1))
    ++visuals;
  for (const auto& e : fs::directory_iterator(d / "meshes"))
    servos += e.path().filename().string().rfind("servo_", 0) == 0;
  EXPECT_EQ(servos, 17u);
  EXPECT_EQ(visuals, 18u + 17u);  // 18 links' parts, 17 servos
  EXPECT_TRUE(fs::exists(d / "meshes" / "torso_front.stl"));
  EXPECT_NE(u.find("meshdir=\"meshes\""), std::string::npos);
  // To stdout: the skeleton alone (no folder for meshes).
  const Result s = run("urdf lizard");
  ASSERT_EQ(s.code, 0) << s.output;
  EXPECT_EQ(s.output.find("<visual>"), std::string::npos);
  EXPECT_NE(s.output.find("<joint "), std::string::npos);
}
