// The skinbot command line (src/cli/main.cpp): help, and an unknown command exits 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "pipeline/cli_util.h"

namespace fs = std::filesystem;

namespace {

using Result = skinbot::test::CliResult;
Result run(const std::string& args) { return skinbot::test::runSkinbot(args); }

}  // namespace

TEST(Cli, HelpAndUnknownCommand) {
  Result r = run("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("run"), std::string::npos);
  EXPECT_NE(r.output.find("imgdiff"), std::string::npos);
  EXPECT_EQ(run("run --help").code, 0);
  EXPECT_EQ(run("frobnicate").code, 2);
}
