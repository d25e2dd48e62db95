// `skinbot imgdiff` (src/pipeline/imgdiff_command.cpp) on renders of a real run: exit codes
// 0 / 1 / 2 and the diff report.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "pipeline/cli_short_names.h"
#include "pipeline/cli_util.h"

namespace fs = std::filesystem;

namespace {

std::string smallScenario(const std::string& robot, const std::string& extra_output = "",
                          const std::string& design = "enabled = false\n") {
  return skinbot::test::smallRunScenario(robot, extra_output, design);
}

}  // namespace

TEST(Cli, ImgdiffExitCodes) {
  const fs::path d = freshDir("imgdiff");
  write(d / "s.toml", smallScenario("beetle", "video = false\nreport = false\n"));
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
