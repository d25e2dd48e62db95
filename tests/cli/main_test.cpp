// The skinbot command line (src/cli/main.cpp): help, an unknown command exits 2, and imgdiff's
// directory mode end to end (exit 0 / 1 / 2, the triage page, --update).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "pipeline/cli_util.h"
#include "report/image.h"

namespace fs = std::filesystem;

namespace {

using Result = skinbot::test::CliResult;
Result run(const std::string& args) { return skinbot::test::runSkinbot(args); }

// A grey ramp with a band, so a mark on it is a real change.
skinbot::report::Image ramp(int w, int h, bool marked = false) {
  skinbot::report::Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = img.at(x, y);
      p[0] = static_cast<std::uint8_t>(40 + 2 * x), p[1] = static_cast<std::uint8_t>(60 + y);
      p[2] = static_cast<std::uint8_t>(y > h / 2 ? 50 : 180);
      if (marked && x >= 20 && x < 28 && y >= 10 && y < 18) p[0] = p[1] = p[2] = 0;
    }
  return img;
}

}  // namespace

TEST(Cli, HelpAndUnknownCommand) {
  Result r = run("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("run"), std::string::npos);
  EXPECT_NE(r.output.find("imgdiff"), std::string::npos);
  EXPECT_EQ(run("run --help").code, 0);
  EXPECT_EQ(run("frobnicate").code, 2);
}

TEST(Cli, ImgdiffDirectoryMode) {
  const fs::path d = skinbot::test::freshCliDir("imgdiff_dirs");
  using skinbot::report::writePng;
  for (const char* tree : {"golden", "run"}) {
    writePng(d / tree / "renders/front.png", ramp(96, 64));
    writePng(d / tree / "plots/torque.png", ramp(80, 60));
    writePng(d / tree / "video/frames/f000.png", ramp(40, 30));
  }
  const std::string g = (d / "golden").string(), r = (d / "run").string();
  Result same = run("imgdiff " + g + " " + g);
  EXPECT_EQ(same.code, 0) << same.output;
  EXPECT_NE(same.output.find("3 images: 3 pass"), std::string::npos) << same.output;

  writePng(d / "run/plots/torque.png", ramp(80, 60, true));
  Result diff = run("imgdiff " + g + " " + r + " --out " + (d / "triage").string());
  EXPECT_EQ(diff.code, 1) << diff.output;
  EXPECT_NE(diff.output.find("plots/torque.png: DIFFERENT"), std::string::npos) << diff.output;
  const std::string html = skinbot::test::readText(d / "triage/index.html");
  EXPECT_NE(html.find("plots/torque.png: DIFFERENT"), std::string::npos);
  EXPECT_TRUE(fs::exists(d / "triage/files/plots/torque.png/diff.png"));

  EXPECT_EQ(run("imgdiff " + g + " " + (d / "missing").string()).code, 2);
  EXPECT_EQ(run("imgdiff " + g + " " + r + " --tolerance blob:2").code, 2);
  Result upd = run("imgdiff " + g + " " + r + " --update");
  EXPECT_EQ(upd.code, 0) << upd.output;
  EXPECT_NE(upd.output.find("imgdiff: updated plots/torque.png"), std::string::npos) << upd.output;
  EXPECT_EQ(run("imgdiff " + g + " " + r).code, 0);
}
