// `skinbot check-mesh` and `skinbot shape` (src/pipeline/mesh_commands.cpp): exit codes and
// the defect named.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "pipeline/cli_util.h"

namespace fs = std::filesystem;

namespace {

using Result = skinbot::test::CliResult;
Result run(const std::string& args) { return skinbot::test::runSkinbot(args); }
fs::path freshDir(const std::string& name) { return skinbot::test::freshCliDir(name); }
void write(const fs::path& p, const std::string& s) { skinbot::test::writeText(p, s); }

}  // namespace

TEST(Cli, CheckMeshAndShapeCommands) {
  const fs::path d = freshDir("mesh");
  Result r =
      run("check-mesh " + (fs::path(SKINBOT_SOURCE_DIR) / "robots/beetle/body.obj").string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("watertight"), std::string::npos);
  write(d / "open.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  r = run("check-mesh " + (d / "open.obj").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("open boundary of 3 edges"), std::string::npos) << r.output;
  r = run("shape beetle --out " + (d / "b.obj").string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(d / "b.obj"));
}
