// `skinbot urdf` (src/pipeline/urdf_command.cpp) writes the skeleton of a built-in robot.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "pipeline/cli_util.h"

namespace fs = std::filesystem;

namespace {

using Result = skinbot::test::CliResult;
Result run(const std::string& args) { return skinbot::test::runSkinbot(args); }
fs::path freshDir(const std::string& name) { return skinbot::test::freshCliDir(name); }

}  // namespace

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
}
