// The default tolerance of compareImages on a render-like image at 160 x 120 and 1280 x 720:
// a 7 x 7 mark fails (a compact blob of differing pixels), while a lossless re-encode, a JPEG
// q95 round trip, a one-pixel shift of the anti-aliased robot and scattered anti-aliasing noise
// pass. Also the blob report (message and diff image).
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "report/imgdiff/image_diff.h"
#include "report/imgdiff/render_like.h"

using namespace skinbot;
using namespace skinbot::report;
using test::imageFromRgbMat;
using test::renderLikeScene;

namespace {

struct Size2 {
  int w, h;
};

class DefaultTolerance : public ::testing::TestWithParam<Size2> {
 protected:
  void SetUp() override {
    base_mat_ = renderLikeScene(GetParam().w, GetParam().h);
    base_ = imageFromRgbMat(base_mat_);
  }
  int w() const { return GetParam().w; }
  int h() const { return GetParam().h; }
  // A solid mark (no anti-aliasing) of side n px with top-left corner (x, y).
  Image marked(int x, int y, int n, cv::Scalar rgb = cv::Scalar(255, 0, 0)) const {
    cv::Mat m = base_mat_.clone();
    cv::rectangle(m, cv::Rect(x, y, n, n), rgb, cv::FILLED);
    return imageFromRgbMat(m);
  }
  void log(const char* what, const DiffResult& r) const {
    std::printf("[ metrics  ] %dx%d %s: %s\n", w(), h(), what, r.summary().c_str());
  }
  cv::Mat base_mat_;  // the scene, RGB
  Image base_;
};

size_t countColour(const Image& img, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  size_t n = 0;
  for (size_t i = 0; i < img.rgb.size(); i += 3)
    n += img.rgb[i] == r && img.rgb[i + 1] == g && img.rgb[i + 2] == b;
  return n;
}

}  // namespace

TEST_P(DefaultTolerance, CompactMarksFailWithTheirBlobReported) {
  // On the body (shaded gradient) and on the flat-ish background.
  for (const auto& [fx, fy] : {std::pair{0.45, 0.40}, std::pair{0.2, 0.2}}) {
    const int x = static_cast<int>(fx * w()), y = static_cast<int>(fy * h());
    const DiffResult r = compareImages(base_, marked(x, y, 7));
    log("7x7 red mark", r);
    EXPECT_FALSE(r.within_tolerance) << r.summary();
    EXPECT_EQ(r.differing_pixels, 49u) << r.summary();
    ASSERT_EQ(r.blobs.size(), 1u) << r.summary();
    const DiffBlob& b = r.blobs[0];
    EXPECT_EQ(b.x0, x);
    EXPECT_EQ(b.y0, y);
    EXPECT_EQ(b.width(), 7);
    EXPECT_EQ(b.height(), 7);
    EXPECT_EQ(b.pixels, 49u);
    EXPECT_EQ(b.core_pixels, 25u);  // 5 x 5 survive the 3 x 3 erosion
    const std::string where = "7x7 px, 49 px at x " + std::to_string(x) + "-" +
                              std::to_string(x + 6) + ", y " + std::to_string(y) + "-" +
                              std::to_string(y + 6);
    EXPECT_NE(r.summary().find("1 blob (3x3 erosion): " + where), std::string::npos) << r.summary();
    // The diff image frames the blob in magenta, 2 px outside its box: 11 x 11 outline.
    EXPECT_EQ(countColour(r.diff_image, 255, 0, 255), 40u);
    for (const auto& [px, py] : {std::pair{x - 2, y - 2}, std::pair{x + 8, y + 8},
                                 std::pair{x + 3, y - 2}, std::pair{x - 2, y + 3}}) {
      const std::uint8_t* p = r.diff_image.at(px, py);
      EXPECT_TRUE(p[0] == 255 && p[1] == 0 && p[2] == 255) << px << "," << py;
    }
    EXPECT_EQ(countColour(r.diff_image, 255, 0, 0), 49u);
    // The same mark still fails after the marked image went through JPEG q95.
    const DiffResult rj = compareImages(base_, test::jpegRoundTrip(marked(x, y, 7), 95));
    EXPECT_FALSE(rj.within_tolerance) << rj.summary();
    EXPECT_FALSE(rj.blobs.empty()) << rj.summary();
  }
  {
    SCOPED_TRACE("the smallest failing mark is 3 x 3");
    const int x = w() / 5, y = h() / 5;
    EXPECT_FALSE(compareImages(base_, marked(x, y, 3)).within_tolerance);
    const DiffResult r2 = compareImages(base_, marked(x, y, 2));
    EXPECT_EQ(r2.differing_pixels, 4u);
    EXPECT_TRUE(r2.within_tolerance) << r2.summary();
    // Blob criterion off (blob_erosion 0): the 7 x 7 mark is only 49 px and passes the 5 % net,
    // which is how the old default let it through; erosion 1 flags even the 2 x 2 mark.
    DiffOptions off;
    off.blob_erosion = 0;
    EXPECT_TRUE(compareImages(base_, marked(x, y, 7), off).within_tolerance);
    DiffOptions strict;
    strict.blob_erosion = 1;
    EXPECT_FALSE(compareImages(base_, marked(x, y, 2), strict).within_tolerance);
  }
}

TEST_P(DefaultTolerance, LosslessAndJpegQ95ReencodesPass) {
  std::vector<uchar> bytes;
  cv::Mat bgr, rgb;
  cv::cvtColor(base_mat_, bgr, cv::COLOR_RGB2BGR);
  ASSERT_TRUE(cv::imencode(".png", bgr, bytes, {cv::IMWRITE_PNG_COMPRESSION, 1}));
  cv::cvtColor(cv::imdecode(bytes, cv::IMREAD_COLOR), rgb, cv::COLOR_BGR2RGB);
  const DiffResult r = compareImages(base_, imageFromRgbMat(rgb));
  EXPECT_TRUE(r.identical);
  EXPECT_TRUE(r.within_tolerance);
  {
    SCOPED_TRACE("JPEG q95 round trip");
    const Image j = test::jpegRoundTrip(base_, 95);
    ASSERT_NE(j.rgb, base_.rgb);
    const DiffResult rq = compareImages(base_, j);
    log("JPEG q95", rq);
    EXPECT_TRUE(rq.within_tolerance) << rq.summary();
    EXPECT_TRUE(rq.blobs.empty());
  }
}

TEST_P(DefaultTolerance, OnePixelShiftOfTheAntialiasedRobotPasses) {
  for (const double shift : {1.0, 0.5}) {
    const Image moved = imageFromRgbMat(renderLikeScene(w(), h(), shift));
    DiffOptions raw;
    raw.detect_antialiasing = false;
    raw.blob_erosion = 1;
    const DiffResult without = compareImages(base_, moved, raw);
    ASSERT_FALSE(without.within_tolerance) << "the shift must change pixels: " << shift;
    const DiffResult r = compareImages(base_, moved);
    log(shift == 1.0 ? "1 px shift" : "0.5 px shift", r);
    EXPECT_TRUE(r.within_tolerance) << shift << " px: " << r.summary();
    EXPECT_TRUE(r.blobs.empty()) << shift << " px: " << r.summary();
  }
}

TEST_P(DefaultTolerance, ScatteredAntialiasingNoiseAndThinLinesPass) {
  // Every third edge pixel (one differing from a 4-neighbour by > 30 grey levels) changes by
  // up to +-60 levels, as another rasteriser's coverage would, plus isolated random pixels.
  std::mt19937 rng(11);
  Image noisy = base_;
  size_t changed = 0;
  for (int y = 1; y + 1 < h(); ++y)
    for (int x = 1; x + 1 < w(); ++x) {
      const std::uint8_t* c = base_.at(x, y);
      bool edge = false;
      for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}})
        edge |= std::abs(int(c[1]) - int(base_.at(x + dx, y + dy)[1])) > 30;
      if (!edge || rng() % 3 != 0) continue;
      const int delta = static_cast<int>(rng() % 121) - 60;
      for (int k = 0; k < 3; ++k)
        noisy.at(x, y)[k] = static_cast<std::uint8_t>(std::clamp(int(c[k]) + delta, 0, 255));
      ++changed;
    }
  const size_t isolated = static_cast<size_t>(w()) * h() / 2000;
  for (size_t i = 0; i < isolated; ++i) {
    std::uint8_t* p = noisy.at(static_cast<int>(rng() % w()), static_cast<int>(rng() % h()));
    p[0] = static_cast<std::uint8_t>(rng()), p[1] = static_cast<std::uint8_t>(rng());
  }
  const DiffResult r = compareImages(base_, noisy);
  log("scattered AA noise", r);
  EXPECT_GT(changed, 20u);
  EXPECT_GT(r.differing_pixels, 0u);
  EXPECT_TRUE(r.within_tolerance) << r.summary();
  // Without the erosion every one of those pixels would count as a blob.
  DiffOptions strict;
  strict.blob_erosion = 1;
  EXPECT_FALSE(compareImages(base_, noisy, strict).within_tolerance);
  {
    SCOPED_TRACE("a lost 1-px line vanishes under the erosion");
    // A 1-px line (a lost grid line) is not a compact blob: it passes by design.
    cv::Mat m = base_mat_.clone();
    cv::line(m, {w() / 10, h() / 8}, {w() / 2, h() / 8}, cv::Scalar(0, 0, 0), 1);
    const DiffResult rl = compareImages(base_, imageFromRgbMat(m));
    EXPECT_GT(rl.differing_pixels, 10u);
    EXPECT_TRUE(rl.blobs.empty());
    EXPECT_TRUE(rl.within_tolerance) << rl.summary();
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, DefaultTolerance,
                         ::testing::Values(Size2{160, 120}, Size2{1280, 720}),
                         [](const auto& info) {
                           return std::to_string(info.param.w) + "x" + std::to_string(info.param.h);
                         });

TEST(DiffBlobs, SummaryListsAtMostFiveBlobsAndSeveralBlobsAreSeparate) {
  Image a(80, 40, 200), b = a;
  for (int i = 0; i < 7; ++i)  // seven 4x4 marks, 10 px apart, one 5x4
    for (int y = 5; y < 9; ++y)
      for (int x = 10 * i + 2; x < 10 * i + (i == 3 ? 7 : 6); ++x) std::memset(b.at(x, y), 0, 3);
  const DiffResult r = compareImages(a, b);
  ASSERT_EQ(r.blobs.size(), 7u) << r.summary();
  EXPECT_EQ(r.blobs[0].pixels, 20u);  // the 5 x 4 mark comes first
  EXPECT_EQ(r.blobs[0].x0, 32);
  EXPECT_EQ(r.blobs[1].x0, 2);  // then the 4 x 4 marks in reading order
  EXPECT_NE(r.summary().find("7 blobs (3x3 erosion): 5x4 px, 20 px at x 32-36, y 5-8; 4x4 px"),
            std::string::npos)
      << r.summary();
  EXPECT_NE(r.summary().find("; +2 more)"), std::string::npos) << r.summary();
}
