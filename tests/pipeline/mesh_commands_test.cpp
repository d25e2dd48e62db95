// `skinbot check-mesh` and `skinbot shape` (src/pipeline/mesh_commands.cpp): exit codes and
// the defect named.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "pipeline/cli_short_names.h"
#include "pipeline/cli_util.h"

namespace fs = std::filesystem;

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
