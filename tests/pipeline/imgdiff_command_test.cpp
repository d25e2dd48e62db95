// `skinbot imgdiff` (src/pipeline/imgdiff_command.cpp) on renders of a real run: exit codes
// 0 / 1 / 2 and the diff report.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "pipeline/cli_short_names.h"
#include "pipeline/cli_util.h"

namespace fs = std::filesystem;

TEST(Cli, ImgdiffExitCodes) {
  const fs::path d = freshDir("imgdiff");
  // At 3000 skin vertices (the robot's 14,152 cost 13 s CPU for renders that show the same).
  write(d / "s.toml", skinbot::test::smallRunScenario("beetle", "video = false\nreport = false\n",
                                                      "enabled = false\nskin_vertices = 3000\n"));
  ASSERT_EQ(run("run " + (d / "s.toml").string() + " --out " + (d / "a").string()).code, 0);
  const std::string png = (d / "a/renders/front.png").string();
  EXPECT_EQ(run("imgdiff " + png + " " + png).code, 0);
  EXPECT_EQ(run("imgdiff " + png + " " + (d / "missing.png").string()).code, 2);
  EXPECT_EQ(run("imgdiff " + png + " " + (d / "a/renders/top.png").string() + " --out " +
                (d / "diff").string())
                .code,
            1);
  EXPECT_TRUE(fs::exists(d / "diff/diff.png"));
  EXPECT_TRUE(fs::exists(d / "diff/index.html"));
  EXPECT_EQ(run("imgdiff " + png + " " + png + " --tolerance bogus").code, 2);
}
