// runImgdiffDirs / compareImageDirs on a run-directory-like tree made here: renders, plots and
// video frames in subfolders, per-file tolerances, the HTML triage page, missing and extra
// images, exit codes 0 / 1 / 2, and --update.
#include "report/imgdiff/imgdiff_dirs.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "core/error.h"
#include "io/atomic_file.h"
#include "report/imgdiff/render_like.h"

namespace fs = std::filesystem;
using namespace skinbot;
using namespace skinbot::report;

namespace {

// A line plot like the reports' (white, axes, two anti-aliased curves, a label).
Image plot(bool with_marker = false) {
  cv::Mat m(120, 160, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::line(m, {20, 100}, {150, 100}, cv::Scalar(0, 0, 0), 1);
  cv::line(m, {20, 100}, {20, 10}, cv::Scalar(0, 0, 0), 1);
  for (int i = 0; i < 12; ++i) {
    const cv::Point a(20 + 10 * i, 60 - static_cast<int>(30 * std::sin(0.5 * i)));
    const cv::Point b(30 + 10 * i, 60 - static_cast<int>(30 * std::sin(0.5 * (i + 1))));
    cv::line(m, a, b, cv::Scalar(31, 119, 180), 2, cv::LINE_AA);
    cv::line(m, a + cv::Point(0, 20), b + cv::Point(0, 20), cv::Scalar(214, 39, 40), 2,
             cv::LINE_AA);
  }
  cv::putText(m, "torque (N m)", {25, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  if (with_marker) cv::circle(m, {90, 40}, 4, cv::Scalar(0, 160, 0), cv::FILLED, cv::LINE_AA);
  return test::imageFromRgbMat(m);
}

class ImgdiffDirs : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("skinbot_imgdiff_dirs_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(root_);
    makeRun(root_ / "golden");
    makeRun(root_ / "run");
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(root_);
  }
  static void makeRun(const fs::path& d) {
    writePng(d / "renders/front.png", test::imageFromRgbMat(test::renderLikeScene(160, 120)));
    writePng(d / "renders/side.png", test::imageFromRgbMat(test::renderLikeScene(120, 90)));
    writePng(d / "plots/torque.png", plot());
    writePng(d / "video/frames/f000.png", test::imageFromRgbMat(test::renderLikeScene(80, 60)));
    io::writeFileAtomic(d / "summary.json", "{}\n");  // not an image: ignored
  }
  int run(const fs::path& e, const fs::path& a, bool with_out = true, bool update = false,
          const DiffOptions& o = {}) {
    out_.str("");
    std::optional<fs::path> page;
    if (with_out) page = root_ / "triage";
    return runImgdiffDirs(e, a, o, page, update, out_);
  }
  std::string page() const { return io::readFile(root_ / "triage" / "index.html"); }
  fs::path root_;
  std::ostringstream out_;
};

}  // namespace

TEST_F(ImgdiffDirs, RunDirectoryAgainstItselfPasses) {
  EXPECT_EQ(run(root_ / "golden", root_ / "golden"), 0) << out_.str();
  EXPECT_NE(out_.str().find("imgdiff: 4 images: 4 pass (4 identical), 0 different, 0 missing, "
                            "0 extra, 0 unreadable\n"),
            std::string::npos)
      << out_.str();
  EXPECT_NE(out_.str().find("imgdiff: report " + (root_ / "triage/index.html").string()),
            std::string::npos);
  const std::string html = page();
  EXPECT_NE(html.find("all images pass"), std::string::npos);
  EXPECT_NE(html.find("video/frames/f000.png"), std::string::npos);
  EXPECT_EQ(html.find("summary.json"), std::string::npos);
  EXPECT_FALSE(fs::exists(root_ / "triage/files"));
  // A second, separately written tree with the same pixels passes too.
  EXPECT_EQ(run(root_ / "golden", root_ / "run", false), 0) << out_.str();
}

TEST_F(ImgdiffDirs, ChangedPlotExitsOneAndTheTriagePageNamesIt) {
  writePng(root_ / "run/plots/torque.png", plot(true));
  EXPECT_EQ(run(root_ / "golden", root_ / "run"), 1) << out_.str();
  const std::string text = out_.str();
  EXPECT_NE(text.find("imgdiff: plots/torque.png: DIFFERENT ("), std::string::npos) << text;
  EXPECT_NE(text.find("1 blob (3x3 erosion): "), std::string::npos) << text;
  EXPECT_EQ(text.find("renders/front.png"), std::string::npos) << "passing files stay quiet";
  EXPECT_NE(text.find("4 images: 3 pass (3 identical), 1 different"), std::string::npos) << text;
  const std::string html = page();
  EXPECT_NE(html.find("<h2 class=\"bad\">plots/torque.png: DIFFERENT</h2>"), std::string::npos);
  for (const char* f : {"expected.png", "actual.png", "diff.png"}) {
    EXPECT_NE(html.find(std::string("src=\"files/plots/torque.png/") + f + "\""), std::string::npos)
        << f;
    EXPECT_TRUE(fs::is_regular_file(root_ / "triage/files/plots/torque.png" / f)) << f;
  }
  EXPECT_NE(html.find("<li>"), std::string::npos) << "blob list";
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos);
  // The page shows only failing images; after a fix the stale files/ folder is gone.
  EXPECT_FALSE(fs::exists(root_ / "triage/files/renders"));
  writePng(root_ / "run/plots/torque.png", plot());
  EXPECT_EQ(run(root_ / "golden", root_ / "run"), 0) << out_.str();
  EXPECT_FALSE(fs::exists(root_ / "triage/files"));
}

TEST_F(ImgdiffDirs, MissingDirectoryOrFileAgainstDirectoryExitsTwo) {
  EXPECT_EQ(run(root_ / "golden", root_ / "nope"), 2);
  EXPECT_NE(out_.str().find("imgdiff: error: actual directory '" + (root_ / "nope").string() +
                            "' does not exist"),
            std::string::npos)
      << out_.str();
  EXPECT_EQ(run(root_ / "nope", root_ / "run"), 2);
  EXPECT_NE(out_.str().find("expected directory"), std::string::npos) << out_.str();
  EXPECT_EQ(run(root_ / "golden", root_ / "run/plots/torque.png"), 2);
  EXPECT_NE(out_.str().find("is not a directory"), std::string::npos) << out_.str();
  EXPECT_FALSE(fs::exists(root_ / "triage"));
}

TEST_F(ImgdiffDirs, MissingAndExtraImagesAreReportedAndFail) {
  fs::remove(root_ / "run/renders/side.png");
  writePng(root_ / "run/plots/new_plot.png", plot());
  EXPECT_EQ(run(root_ / "golden", root_ / "run"), 1) << out_.str();
  const std::string text = out_.str();
  EXPECT_NE(text.find("imgdiff: renders/side.png: missing in ACTUAL"), std::string::npos) << text;
  EXPECT_NE(text.find("imgdiff: plots/new_plot.png: extra: no expected image"), std::string::npos)
      << text;
  EXPECT_NE(text.find("5 images: 3 pass (3 identical), 0 different, 1 missing, 1 extra"),
            std::string::npos)
      << text;
  const std::string html = page();
  EXPECT_NE(html.find("renders/side.png: MISSING"), std::string::npos);
  EXPECT_NE(html.find("plots/new_plot.png: EXTRA"), std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(root_ / "triage/files/renders/side.png/expected.png"));
  EXPECT_TRUE(fs::is_regular_file(root_ / "triage/files/plots/new_plot.png/actual.png"));
  // An extra file that is no image still gets its line and the page is written.
  io::writeFileAtomic(root_ / "run/plots/broken.png", "not a png");
  EXPECT_EQ(run(root_ / "golden", root_ / "run"), 1) << out_.str();
  EXPECT_NE(page().find("cannot read image"), std::string::npos);
}

TEST_F(ImgdiffDirs, UnreadableImageExitsTwoAndTheOthersAreStillCompared) {
  io::writeFileAtomic(root_ / "run/renders/side.png", "not a png");
  writePng(root_ / "run/plots/torque.png", plot(true));
  EXPECT_EQ(run(root_ / "golden", root_ / "run"), 2) << out_.str();
  EXPECT_NE(out_.str().find("imgdiff: renders/side.png: error: "), std::string::npos) << out_.str();
  EXPECT_NE(out_.str().find("plots/torque.png: DIFFERENT"), std::string::npos) << out_.str();
  EXPECT_NE(page().find("renders/side.png: ERROR"), std::string::npos);
}

TEST_F(ImgdiffDirs, PerFileToleranceFromTheExpectedDirectory) {
  writePng(root_ / "run/plots/torque.png", plot(true));
  io::writeFileAtomic(root_ / "golden" / kToleranceFileName,
                      "# plots may gain markers\n"
                      "plots/*.png   blob:off, px:5%\n"
                      "\n"
                      "renders/**/nothing.png ssim:0.9\n");
  EXPECT_EQ(run(root_ / "golden", root_ / "run"), 0) << out_.str();
  EXPECT_NE(out_.str().find("imgdiff: note: " + (root_ / "golden" / kToleranceFileName).string() +
                            ":4: pattern \"renders/**/nothing.png\" matches no image"),
            std::string::npos)
      << out_.str();
  EXPECT_NE(page().find("blob:off, px:5% (imgdiff_tolerance.txt:2)"), std::string::npos);
  // The last matching rule wins: a later, stricter rule for this one file fails it again.
  io::writeFileAtomic(root_ / "golden" / kToleranceFileName,
                      "plots/*.png blob:off,px:5%\nplots/torque.png blob:3\n");
  EXPECT_EQ(run(root_ / "golden", root_ / "run"), 1) << out_.str();
  // A bad line exits 2 and names the file and line.
  io::writeFileAtomic(root_ / "golden" / kToleranceFileName, "plots/*.png\n");
  EXPECT_EQ(run(root_ / "golden", root_ / "run"), 2);
  EXPECT_NE(
      out_.str().find(kToleranceFileName + std::string(":1: \"plots/*.png\" has no tolerance")),
      std::string::npos)
      << out_.str();
  io::writeFileAtomic(root_ / "golden" / kToleranceFileName, "\n# x\nplots/*.png blob:4\n");
  EXPECT_EQ(run(root_ / "golden", root_ / "run"), 2);
  EXPECT_NE(out_.str().find(":3: tolerance \"blob:4\""), std::string::npos) << out_.str();
}

TEST_F(ImgdiffDirs, UpdateRefreshesChangedAndNewGoldensAndKeepsStaleOnes) {
  writePng(root_ / "run/plots/torque.png", plot(true));
  writePng(root_ / "run/plots/new_plot.png", plot());
  fs::remove(root_ / "run/renders/side.png");
  EXPECT_EQ(run(root_ / "golden", root_ / "run", false, true), 0) << out_.str();
  const std::string text = out_.str();
  EXPECT_NE(text.find("imgdiff: updated plots/torque.png\n"), std::string::npos) << text;
  EXPECT_NE(text.find("imgdiff: updated plots/new_plot.png (new)\n"), std::string::npos) << text;
  EXPECT_NE(text.find("imgdiff: kept renders/side.png, not produced by ACTUAL"), std::string::npos)
      << text;
  EXPECT_NE(text.find("imgdiff: update: 2 written, 2 unchanged"), std::string::npos) << text;
  EXPECT_EQ(readImage(root_ / "golden/plots/torque.png").rgb, plot(true).rgb);
  EXPECT_TRUE(fs::exists(root_ / "golden/renders/side.png"));
  // Now only the stale golden differs.
  EXPECT_EQ(run(root_ / "golden", root_ / "run", false), 1);
  EXPECT_NE(out_.str().find("1 missing, 0 extra"), std::string::npos) << out_.str();
  // An unreadable golden is replaced; an unreadable new image is an error and is not copied.
  io::writeFileAtomic(root_ / "golden/plots/torque.png", "broken golden");
  EXPECT_EQ(run(root_ / "golden", root_ / "run", false, true), 0) << out_.str();
  EXPECT_EQ(readImage(root_ / "golden/plots/torque.png").rgb, plot(true).rgb);
  io::writeFileAtomic(root_ / "run/plots/zz_broken.png", "not a png");
  EXPECT_EQ(run(root_ / "golden", root_ / "run", false, true), 2) << out_.str();
  EXPECT_FALSE(fs::exists(root_ / "golden/plots/zz_broken.png"));
  fs::remove(root_ / "run/plots/zz_broken.png");
  // Update into a golden directory that does not exist yet creates it.
  EXPECT_EQ(run(root_ / "fresh", root_ / "run", false, true), 0) << out_.str();
  EXPECT_EQ(run(root_ / "fresh", root_ / "run", false), 0) << out_.str();
}

TEST(ImgdiffGlob, SegmentsAndDoubleStar) {
  EXPECT_TRUE(globMatch("plots/*.png", "plots/torque.png"));
  EXPECT_FALSE(globMatch("plots/*.png", "plots/sub/torque.png"));
  EXPECT_FALSE(globMatch("*.png", "plots/torque.png"));
  EXPECT_TRUE(globMatch("**/*.png", "plots/sub/torque.png"));
  EXPECT_TRUE(globMatch("**/*.png", "top.png"));
  EXPECT_TRUE(globMatch("renders/**", "renders/a/b.jpg"));
  EXPECT_TRUE(globMatch("video/f??.png", "video/f01.png"));
  EXPECT_FALSE(globMatch("video/f??.png", "video/f1.png"));
  EXPECT_FALSE(globMatch("a?b", "a/b"));
  EXPECT_TRUE(globMatch("exact.png", "exact.png"));
  EXPECT_FALSE(globMatch("exact.png", "exact.png2"));
}

TEST(ImgdiffTolerance, RulesParseOnTopOfTheBase) {
  DiffOptions base;
  base.threshold = 0.2;
  const auto rules =
      parseToleranceRules("a.png px:1%\n  # c\n b/*.jpg\tssim:0.95 \n", "t.txt", base);
  ASSERT_EQ(rules.size(), 2u);
  EXPECT_EQ(rules[0].pattern, "a.png");
  EXPECT_DOUBLE_EQ(rules[0].options.max_diff_fraction, 0.01);
  EXPECT_DOUBLE_EQ(rules[0].options.threshold, 0.2);
  EXPECT_EQ(rules[1].line, 3);
  EXPECT_EQ(rules[1].spec, "ssim:0.95");
  EXPECT_DOUBLE_EQ(rules[1].options.min_ssim, 0.95);
  EXPECT_THROW(parseToleranceRules("/abs.png px:1%\n", "t.txt", base), Error);
}
