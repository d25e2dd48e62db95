// support/golden.h: creating, comparing and updating goldens, reports and sidecars.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "io/atomic_file.h"
#include "support/golden.h"

namespace fs = std::filesystem;
using namespace skinbot;
using namespace skinbot::report;

namespace {

Image pattern(int w = 40, int h = 30) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = img.at(x, y);
      p[0] = static_cast<std::uint8_t>(5 * x);
      p[1] = static_cast<std::uint8_t>(7 * y);
      p[2] = 128;
    }
  return img;
}

Image withMark(Image img) {
  for (int y = 2; y < 10; ++y)
    for (int x = 2; x < 10; ++x) std::memset(img.at(x, y), 255, 3);
  return img;
}

class Golden : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("skinbot_golden_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(root_);
    settings_.golden_dir = root_ / "golden";
    settings_.artefact_root = root_ / "Testing" / "imgdiff";
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(root_);
  }
  ::testing::AssertionResult check(const Image& img, const std::string& name,
                                   const std::string& renderer = "llvmpipe / Mesa 22.3.6",
                                   bool update = false) {
    test::GoldenSettings s = settings_;
    s.update = update;
    return test::matchesGolden(img, name, DiffOptions{}, renderer, s);
  }
  fs::path root_;
  test::GoldenSettings settings_;
};

}  // namespace

TEST_F(Golden, MissingGoldenFailsWithCreationHint) {
  const auto r = check(pattern(), "render/front");
  ASSERT_FALSE(r);
  const std::string m = r.message();
  EXPECT_NE(m.find((settings_.golden_dir / "render/front.png").string()), std::string::npos) << m;
  EXPECT_NE(m.find("SKINBOT_UPDATE_GOLDEN=1 make test"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(settings_.golden_dir));
}

TEST_F(Golden, UpdateWritesGoldenAndSidecarThenComparisonPasses) {
  ASSERT_TRUE(check(pattern(), "render/front", "llvmpipe / Mesa 22.3.6", true));
  const fs::path png = settings_.golden_dir / "render/front.png";
  EXPECT_EQ(readImage(png).rgb, pattern().rgb);
  EXPECT_EQ(io::readFile(settings_.golden_dir / "render/front.txt"),
            "renderer: llvmpipe / Mesa 22.3.6\n");
  EXPECT_TRUE(check(pattern(), "render/front"));
  // Updating with the same pixels and renderer leaves the files alone.
  const auto again = check(pattern(), "render/front", "llvmpipe / Mesa 22.3.6", true);
  EXPECT_NE(std::string(again.message()).find("unchanged"), std::string::npos) << again.message();
  // Updating with a new image replaces it.
  ASSERT_TRUE(check(withMark(pattern()), "render/front", "llvmpipe / Mesa 22.3.6", true));
  EXPECT_EQ(readImage(png).rgb, withMark(pattern()).rgb);
}

TEST_F(Golden, MismatchFailsWithSummaryAndWritesReport) {
  ASSERT_TRUE(check(pattern(), "plot/curve", "", true));
  const auto r = check(withMark(pattern()), "plot/curve", "");
  ASSERT_FALSE(r);
  const std::string m = r.message();
  EXPECT_NE(m.find("DIFFERENT (64 px"), std::string::npos) << m;
  const fs::path report = settings_.artefact_root / "plot/curve";
  EXPECT_NE(m.find((report / "index.html").string()), std::string::npos) << m;
  for (const char* f : {"expected.png", "actual.png", "diff.png", "index.html"})
    EXPECT_TRUE(fs::is_regular_file(report / f)) << f;
  EXPECT_EQ(m.find("renderer differs"), std::string::npos) << "same renderer: no note";
  // A passing comparison writes no report.
  EXPECT_TRUE(check(pattern(), "plot/other", "", true));
  EXPECT_TRUE(check(pattern(), "plot/other", ""));
  EXPECT_FALSE(fs::exists(settings_.artefact_root / "plot/other"));
}

TEST_F(Golden, RendererMismatchIsMentionedOnlyWhenComparisonFails) {
  ASSERT_TRUE(check(pattern(), "r", "llvmpipe (LLVM 15.0.6, 256 bits) / Mesa 22.3.6", true));
  EXPECT_TRUE(check(pattern(), "r", "softpipe / Mesa 23.0"));
  const auto r = check(withMark(pattern()), "r", "softpipe / Mesa 23.0");
  ASSERT_FALSE(r);
  const std::string m = r.message();
  EXPECT_NE(m.find("renderer differs"), std::string::npos) << m;
  EXPECT_NE(m.find("'llvmpipe (LLVM 15.0.6, 256 bits) / Mesa 22.3.6'"), std::string::npos) << m;
  EXPECT_NE(m.find("'softpipe / Mesa 23.0'"), std::string::npos) << m;
  // A golden without a sidecar is flagged too.
  fs::remove(settings_.golden_dir / "r.txt");
  const auto no_sidecar = check(withMark(pattern()), "r");
  ASSERT_FALSE(no_sidecar);
  EXPECT_NE(std::string(no_sidecar.message()).find("no renderer sidecar"), std::string::npos);
}

TEST_F(Golden, SizeChangeAndBadNamesFail) {
  ASSERT_TRUE(check(pattern(40, 30), "s", "", true));
  const auto r = check(pattern(30, 40), "s", "");
  ASSERT_FALSE(r);
  EXPECT_NE(std::string(r.message()).find("size mismatch"), std::string::npos) << r.message();
  for (const char* bad : {"", "../escape", "/abs", "a//b", "sp ace", "dir/"}) {
    const auto b = check(pattern(), bad, "", true);
    EXPECT_FALSE(b) << bad;
    EXPECT_NE(std::string(b.message()).find("is invalid"), std::string::npos) << bad;
  }
  EXPECT_FALSE(fs::exists(root_ / "escape.png"));
}

TEST_F(Golden, CorruptGoldenFailsNamingTheFile) {
  io::writeFileAtomic(settings_.golden_dir / "c.png", "not a png");
  const auto r = check(pattern(), "c");
  ASSERT_FALSE(r);
  EXPECT_NE(std::string(r.message()).find((settings_.golden_dir / "c.png").string()),
            std::string::npos)
      << r.message();
  // Update mode replaces it.
  ASSERT_TRUE(check(pattern(), "c", "", true));
  EXPECT_TRUE(check(pattern(), "c", ""));
}

TEST(GoldenDefaults, ExpectMatchesGoldenReportsAMissingGoldenAsFailure) {
  if (test::defaultGoldenSettings().update) GTEST_SKIP() << "would write into the source tree";
  EXPECT_EQ(test::defaultGoldenSettings().golden_dir, fs::path(SKINBOT_GOLDEN_DIR));
  EXPECT_NONFATAL_FAILURE(
      test::expectMatchesGolden(pattern(), "imgdiff_selftest/never_created_golden"),
      "SKINBOT_UPDATE_GOLDEN=1 make test");
}
