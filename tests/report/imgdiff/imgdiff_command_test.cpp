// runImgdiff: exit codes, the one-line verdict, and the report files after a failure.
#include "report/imgdiff/imgdiff_command.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <sstream>

#include "io/atomic_file.h"
#include "report/image.h"

namespace fs = std::filesystem;
using namespace skinbot;
using namespace skinbot::report;

namespace {

// Horizontal grey ramp with a darker band: smooth enough that a 1-level change is noise.
Image ramp(int w = 64, int h = 48) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = img.at(x, y);
      p[0] = static_cast<std::uint8_t>(40 + 3 * x);
      p[1] = static_cast<std::uint8_t>(60 + 2 * y);
      p[2] = static_cast<std::uint8_t>(y > 20 && y < 28 ? 50 : 180);
    }
  return img;
}

class ImgdiffCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("skinbot_imgdiff_cmd_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  fs::path write(const std::string& name, const Image& img) {
    writePng(dir_ / name, img);
    return dir_ / name;
  }
  int run(const fs::path& e, const fs::path& a, std::optional<fs::path> out_dir = std::nullopt,
          ArtefactPolicy policy = ArtefactPolicy::kOnFailure, const DiffOptions& o = {}) {
    out_.str("");
    return runImgdiff(e, a, o, out_dir, out_, policy);
  }
  fs::path dir_;
  std::ostringstream out_;
};

}  // namespace

TEST_F(ImgdiffCommand, IdenticalFilesExitZeroAndWriteNothing) {
  const fs::path e = write("e.png", ramp()), a = write("a.png", ramp());
  EXPECT_EQ(run(e, a, dir_ / "report"), 0);
  EXPECT_EQ(out_.str(), "imgdiff: identical\n");
  EXPECT_FALSE(fs::exists(dir_ / "report"));
}

TEST_F(ImgdiffCommand, SmallChangeIsWithinTolerance) {
  Image b = ramp();
  for (int x = 0; x < b.width; ++x) b.at(x, 5)[0] += 1;
  const fs::path e = write("e.png", ramp()), a = write("a.png", b);
  EXPECT_EQ(run(e, a, dir_ / "report"), 0);
  EXPECT_EQ(out_.str().rfind("imgdiff: within tolerance (0 px = 0%, SSIM=", 0), 0u) << out_.str();
  EXPECT_FALSE(fs::exists(dir_ / "report"));
}

TEST_F(ImgdiffCommand, DifferentImagesExitOneAndWriteTheReport) {
  Image b = ramp();
  for (int y = 4; y < 16; ++y)
    for (int x = 30; x < 42; ++x) std::memset(b.at(x, y), 0, 3);
  const fs::path e = write("e.png", ramp()), a = write("a.png", b);
  const fs::path report = dir_ / "out" / "report";
  EXPECT_EQ(run(e, a, report), 1);
  const std::string text = out_.str();
  EXPECT_EQ(text.rfind("imgdiff: DIFFERENT (144 px = ", 0), 0u) << text;
  EXPECT_NE(text.find("imgdiff: report " + (report / "index.html").string()), std::string::npos);

  for (const char* f : {"expected.png", "actual.png", "diff.png", "index.html"})
    EXPECT_TRUE(fs::is_regular_file(report / f)) << f;
  int n_files = 0;
  for (const auto& entry : fs::directory_iterator(report)) (void)entry, ++n_files;
  EXPECT_EQ(n_files, 4) << "temporary files left behind";

  // The copies are the inputs; the diff marks exactly the square in red.
  EXPECT_EQ(readImage(report / "expected.png").rgb, ramp().rgb);
  EXPECT_EQ(readImage(report / "actual.png").rgb, b.rgb);
  const Image diff = readImage(report / "diff.png");
  int red = 0;
  for (int y = 0; y < diff.height; ++y)
    for (int x = 0; x < diff.width; ++x) {
      const std::uint8_t* p = diff.at(x, y);
      const bool is_red = p[0] == 255 && p[1] == 0 && p[2] == 0;
      red += is_red;
      EXPECT_EQ(is_red, x >= 30 && x < 42 && y >= 4 && y < 16) << x << "," << y;
    }
  EXPECT_EQ(red, 144);

  // Self-contained page: relative image links, no scripts or external resources.
  const std::string html = io::readFile(report / "index.html");
  for (const char* link : {"src=\"expected.png\"", "src=\"actual.png\"", "src=\"diff.png\""})
    EXPECT_NE(html.find(link), std::string::npos) << link;
  EXPECT_EQ(html.find("http"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("src=\"/"), std::string::npos);
  EXPECT_NE(html.find("DIFFERENT"), std::string::npos);
  EXPECT_NE(html.find("144"), std::string::npos);
  EXPECT_NE(html.find(e.string()), std::string::npos);

  // Same inputs again: byte-identical report (deterministic output).
  const std::string first_diff = io::readFile(report / "diff.png");
  EXPECT_EQ(run(e, a, report), 1);
  EXPECT_EQ(io::readFile(report / "index.html"), html);
  EXPECT_EQ(io::readFile(report / "diff.png"), first_diff);
}

TEST_F(ImgdiffCommand, AlwaysPolicyWritesReportForIdenticalImages) {
  const fs::path e = write("e.png", ramp()), a = write("a.png", ramp());
  EXPECT_EQ(run(e, a, dir_ / "report", ArtefactPolicy::kAlways), 0);
  EXPECT_TRUE(fs::exists(dir_ / "report" / "index.html"));
  EXPECT_TRUE(fs::exists(dir_ / "report" / "diff.png"));
  EXPECT_NE(io::readFile(dir_ / "report" / "index.html").find("identical"), std::string::npos);
}

TEST_F(ImgdiffCommand, SizeMismatchExitsOneWithoutDiffImage) {
  const fs::path e = write("e.png", ramp(64, 48)), a = write("a.png", ramp(48, 64));
  EXPECT_EQ(run(e, a, dir_ / "report"), 1);
  EXPECT_NE(out_.str().find("size mismatch: expected 64x48, actual 48x64"), std::string::npos)
      << out_.str();
  EXPECT_TRUE(fs::exists(dir_ / "report" / "index.html"));
  EXPECT_TRUE(fs::exists(dir_ / "report" / "actual.png"));
  EXPECT_FALSE(fs::exists(dir_ / "report" / "diff.png"));
}

TEST_F(ImgdiffCommand, MissingOrUnreadableFileExitsTwoAndNamesIt) {
  const fs::path e = write("e.png", ramp());
  const fs::path missing = dir_ / "nope.png";
  EXPECT_EQ(run(e, missing, dir_ / "report"), 2);
  EXPECT_NE(
      out_.str().find("imgdiff: error: actual image '" + missing.string() + "' does not exist"),
      std::string::npos)
      << out_.str();
  EXPECT_EQ(run(missing, e), 2);
  EXPECT_NE(out_.str().find("expected image '" + missing.string() + "'"), std::string::npos);

  const fs::path junk = dir_ / "junk.png";
  io::writeFileAtomic(junk, "this is not a PNG");
  EXPECT_EQ(run(e, junk), 2);
  EXPECT_NE(out_.str().find(junk.string()), std::string::npos) << out_.str();
  EXPECT_FALSE(fs::exists(dir_ / "report"));
}

TEST_F(ImgdiffCommand, InvalidOptionsExitTwo) {
  const fs::path e = write("e.png", ramp());
  DiffOptions o;
  o.max_diff_fraction = -1;
  EXPECT_EQ(run(e, e, std::nullopt, ArtefactPolicy::kOnFailure, o), 2);
  EXPECT_NE(out_.str().find("max_diff_fraction"), std::string::npos) << out_.str();
}
