// Properties of compareImages on synthetic images: exact fast path, tolerance to lossy
// re-encoding, sensitivity to a small mark, anti-aliasing classification, SSIM/PSNR.
#include "report/imgdiff/image_diff.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "core/error.h"
#include "report/imgdiff/antialiasing.h"
#include "report/imgdiff/ssim.h"

using namespace skinbot;
using namespace skinbot::report;

namespace {

Image fromMat(const cv::Mat& rgb) {
  Image img(rgb.cols, rgb.rows);
  for (int y = 0; y < rgb.rows; ++y)
    std::memcpy(img.at(0, y), rgb.ptr<uchar>(y), static_cast<size_t>(rgb.cols) * 3);
  return img;
}

cv::Mat toMat(const Image& img) {
  cv::Mat m(img.height, img.width, CV_8UC3);
  for (int y = 0; y < img.height; ++y)
    std::memcpy(m.ptr<uchar>(y), img.at(0, y), static_cast<size_t>(img.width) * 3);
  return m;
}

// Smooth synthetic "render": two gradients, a filled anti-aliased disc and an
// anti-aliased ring (channel order RGB).
cv::Mat smoothScene() {
  cv::Mat m(120, 160, CV_8UC3);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x)
      m.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(60 + x), static_cast<uchar>(90 + y),
                                        static_cast<uchar>(200 - x / 2));
  cv::circle(m, {70, 58}, 30, cv::Scalar(230, 200, 60), cv::FILLED, cv::LINE_AA);
  cv::circle(m, {118, 80}, 22, cv::Scalar(40, 40, 90), 3, cv::LINE_AA);
  return m;
}

Image jpegRoundTrip(const Image& img, int quality) {
  std::vector<uchar> bytes;
  cv::Mat bgr;
  cv::cvtColor(toMat(img), bgr, cv::COLOR_RGB2BGR);
  EXPECT_TRUE(cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, quality}));
  cv::Mat decoded = cv::imdecode(bytes, cv::IMREAD_COLOR);
  cv::Mat rgb;
  cv::cvtColor(decoded, rgb, cv::COLOR_BGR2RGB);
  return fromMat(rgb);
}

// A dark anti-aliased disc on a flat light background, centre given in 1/16 px
// (cv::circle's `shift` = 4), so edges can be moved by whole or fractional pixels.
Image discOnFlat(int cx16, int cy16) {
  cv::Mat m(96, 128, CV_8UC3, cv::Scalar(245, 245, 245));
  cv::circle(m, {cx16, cy16}, 28 * 16, cv::Scalar(30, 60, 120), cv::FILLED, cv::LINE_AA, 4);
  return fromMat(m);
}

size_t diffCountColour(const Image& img, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  size_t n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = img.at(x, y);
      n += p[0] == r && p[1] == g && p[2] == b;
    }
  return n;
}

// Independent mean SSIM in plain loops: separable 11-tap Gaussian (sigma 1.5), borders
// mirrored without repeating the edge pixel (OpenCV's BORDER_REFLECT_101).
double referenceSsim(const Image& a, const Image& b) {
  const int w = a.width, h = a.height;
  double k[11], sum = 0;
  for (int i = 0; i < 11; ++i) sum += k[i] = std::exp(-(i - 5) * (i - 5) / (2 * 1.5 * 1.5));
  for (double& v : k) v /= sum;
  auto mirror = [](int i, int n) {  // repeated reflection: windows wider than the image
    while (i < 0 || i >= n) i = i < 0 ? -i : 2 * n - 2 - i;
    return i;
  };
  auto blur = [&](const std::vector<double>& src) {
    std::vector<double> tmp(src.size()), out(src.size());
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        double acc = 0;
        for (int i = 0; i < 11; ++i) acc += k[i] * src[y * w + mirror(x + i - 5, w)];
        tmp[y * w + x] = acc;
      }
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        double acc = 0;
        for (int i = 0; i < 11; ++i) acc += k[i] * tmp[mirror(y + i - 5, h) * w + x];
        out[y * w + x] = acc;
      }
    return out;
  };
  std::vector<double> x(w * h), y(w * h), xx(w * h), yy(w * h), xy(w * h);
  for (int i = 0; i < w * h; ++i) {
    const std::uint8_t *p = &a.rgb[3 * i], *q = &b.rgb[3 * i];
    x[i] = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
    y[i] = 0.299 * q[0] + 0.587 * q[1] + 0.114 * q[2];
    xx[i] = x[i] * x[i], yy[i] = y[i] * y[i], xy[i] = x[i] * y[i];
  }
  const auto mx = blur(x), my = blur(y), sxx = blur(xx), syy = blur(yy), sxy = blur(xy);
  const double c1 = 6.5025, c2 = 58.5225;
  double total = 0;
  for (int i = 0; i < w * h; ++i) {
    const double vx = sxx[i] - mx[i] * mx[i], vy = syy[i] - my[i] * my[i];
    const double cov = sxy[i] - mx[i] * my[i];
    total += (2 * mx[i] * my[i] + c1) * (2 * cov + c2) /
             ((mx[i] * mx[i] + my[i] * my[i] + c1) * (vx + vy + c2));
  }
  return total / (w * h);
}

}  // namespace

TEST(ImageDiff, IdenticalImagesTakeTheExactPath) {
  const Image a = fromMat(smoothScene());
  const DiffResult r = compareImages(a, a);
  EXPECT_TRUE(r.identical);
  EXPECT_TRUE(r.within_tolerance);
  EXPECT_EQ(r.differing_pixels, 0u);
  EXPECT_EQ(r.ssim, 1.0);
  EXPECT_TRUE(std::isinf(r.psnr_db));
  EXPECT_EQ(r.summary(), "identical");
  ASSERT_EQ(r.diff_image.width, a.width);
  EXPECT_EQ(diffCountColour(r.diff_image, 255, 0, 0), 0u);
  // The diff image is a faded copy: every pixel grey and light.
  for (size_t i = 0; i < r.diff_image.rgb.size(); i += 3) {
    ASSERT_EQ(r.diff_image.rgb[i], r.diff_image.rgb[i + 1]);
    ASSERT_EQ(r.diff_image.rgb[i], r.diff_image.rgb[i + 2]);
    ASSERT_GE(r.diff_image.rgb[i], 229);
  }
}

TEST(ImageDiff, OneChangedByteIsNotIdenticalButWithinTolerance) {
  const Image a = fromMat(smoothScene());
  Image b = a;
  b.at(10, 10)[1] ^= 1;
  const DiffResult r = compareImages(a, b);
  EXPECT_FALSE(r.identical);
  EXPECT_TRUE(r.within_tolerance);
  EXPECT_EQ(r.differing_pixels, 0u);  // one level is far below the colour threshold
  EXPECT_GT(r.ssim, 0.9999);
  EXPECT_LT(r.ssim, 1.0);
  EXPECT_NE(r.summary().find("within tolerance"), std::string::npos) << r.summary();
}

TEST(ImageDiff, JpegReencodedSmoothImageIsWithinDefaultTolerance) {
  const Image a = fromMat(smoothScene());
  const Image b = jpegRoundTrip(a, 95);
  ASSERT_NE(a.rgb, b.rgb) << "JPEG should change some bytes";
  const DiffResult r = compareImages(a, b);
  EXPECT_FALSE(r.identical);
  EXPECT_TRUE(r.within_tolerance) << r.summary();
  EXPECT_GT(r.ssim, 0.99);
  EXPECT_GT(r.psnr_db, 35.0);
  EXPECT_LT(r.psnr_db, 80.0);
  std::printf("[ metrics  ] JPEG q95: %s\n", r.summary().c_str());
}

TEST(ImageDiff, SmallDarkMarkIsOutsideDefaultTolerance) {
  const Image a = fromMat(smoothScene());
  cv::Mat marked = smoothScene();
  cv::rectangle(marked, cv::Rect(20, 20, 12, 12), cv::Scalar(0, 0, 0), cv::FILLED);
  const Image b = fromMat(marked);
  const DiffResult r = compareImages(a, b);
  EXPECT_FALSE(r.within_tolerance) << r.summary();
  // Every pixel of the mark is far from the gradient under it, none is anti-aliasing.
  EXPECT_EQ(r.differing_pixels, 144u);
  EXPECT_EQ(r.antialiased_pixels, 0u);
  EXPECT_NEAR(r.differing_fraction, 144.0 / (160 * 120), 1e-12);
  EXPECT_EQ(diffCountColour(r.diff_image, 255, 0, 0), 144u);
  for (int y = 20; y < 32; ++y)
    for (int x = 20; x < 32; ++x) ASSERT_EQ(r.diff_image.at(x, y)[1], 0) << x << "," << y;
  EXPECT_EQ(r.summary().rfind("DIFFERENT", 0), 0u) << r.summary();
  // The same mark on a JPEG-re-encoded copy is still caught.
  const DiffResult rj = compareImages(a, jpegRoundTrip(b, 95));
  EXPECT_FALSE(rj.within_tolerance) << rj.summary();
  EXPECT_GE(rj.differing_pixels, 130u);
}

TEST(ImageDiff, OnePixelShiftOfAntialiasedEdgeIsClassifiedAsAntialiasing) {
  // Disc centre at (64.5, 48.5) px, then moved right by exactly 1 px.
  const Image a = discOnFlat(64 * 16 + 8, 48 * 16 + 8);
  const Image b = discOnFlat(65 * 16 + 8, 48 * 16 + 8);
  DiffOptions no_aa;
  no_aa.detect_antialiasing = false;
  const DiffResult raw = compareImages(a, b, no_aa);
  ASSERT_GT(raw.differing_pixels, 100u) << "the shift must change pixels above the threshold";
  EXPECT_EQ(raw.antialiased_pixels, 0u);
  // Even without the detector the changed ring is 1 px wide: no blob survives the erosion.
  EXPECT_TRUE(raw.blobs.empty()) << raw.summary();
  no_aa.blob_erosion = 1;
  EXPECT_FALSE(compareImages(a, b, no_aa).within_tolerance);

  const DiffResult r = compareImages(a, b);
  EXPECT_EQ(r.differing_pixels + r.antialiased_pixels, raw.differing_pixels);
  EXPECT_EQ(r.differing_pixels, 0u) << r.summary();
  EXPECT_EQ(diffCountColour(r.diff_image, 255, 255, 0), r.antialiased_pixels);
  EXPECT_EQ(diffCountColour(r.diff_image, 255, 0, 0), 0u);
  std::printf("[ metrics  ] 1-px shift: %s; without AA detection: %zu px\n", r.summary().c_str(),
              raw.differing_pixels);
  // The default passes. SSIM knows nothing about anti-aliasing and drops well below 0.99
  // for a shifted edge, which is why the SSIM criterion is off by default.
  EXPECT_TRUE(r.within_tolerance) << r.summary();
  EXPECT_LT(r.ssim, 0.99);
  DiffOptions with_ssim;
  with_ssim.min_ssim = 0.99;
  EXPECT_FALSE(compareImages(a, b, with_ssim).within_tolerance);
}

TEST(ImageDiff, ShiftOfPixelAlignedAntialiasedEdgeIsMostlyAntialiasing) {
  // Centre on a pixel centre: where the rim is nearly vertical OpenCV's ramp is 2 px
  // wide and the dark side of the ramp moves onto the flat neighbour, which the
  // pixelmatch rule cannot confirm as an edge in both images. Those few pixels stay
  // red, but they must lie on the rim.
  const double cx = 64.5, cy = 48.5, radius = 28.0;  // pixel (x, y) has centre (x+0.5, y+0.5)
  const Image a = discOnFlat(64 * 16, 48 * 16);
  const Image b = discOnFlat(65 * 16, 48 * 16);
  const DiffResult r = compareImages(a, b);
  const size_t changed = r.differing_pixels + r.antialiased_pixels;
  ASSERT_GT(changed, 100u);
  EXPECT_GE(r.antialiased_pixels * 10, changed * 9) << r.summary();
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x) {
      const std::uint8_t* p = r.diff_image.at(x, y);
      if (p[0] != 255 || p[1] != 0) continue;
      const double d_a = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
      const double d_b = std::hypot(x + 0.5 - cx - 1, y + 0.5 - cy);
      EXPECT_LT(std::min(std::abs(d_a - radius), std::abs(d_b - radius)), 2.0) << x << "," << y;
    }
}

TEST(ImageDiff, ShiftOfSharpEdgeIsNotAntialiasingButOnlyAWideShiftIsABlob) {
  // A hard-edged square moved by 1 px has no blended pixels: every changed pixel counts, but
  // the changed columns are 1 px wide, so no blob survives the 3 x 3 erosion and the 0.98 %
  // of changed pixels is under the 5 % net. Moved by 3 px, the 3-px-wide strips are blobs.
  const auto squares = [](int shift) {
    std::pair<Image, Image> ab{Image(64, 64, 245), Image(64, 64, 245)};
    for (int y = 20; y < 40; ++y)
      for (int x = 20; x < 40; ++x) {
        std::memset(ab.first.at(x, y), 20, 3);
        std::memset(ab.second.at(x + shift, y), 20, 3);
      }
    return ab;
  };
  const auto [a, b] = squares(1);
  const DiffResult r = compareImages(a, b);
  EXPECT_EQ(r.antialiased_pixels, 0u);
  EXPECT_EQ(r.differing_pixels, 40u);  // one column appears, one disappears
  EXPECT_TRUE(r.blobs.empty());
  EXPECT_TRUE(r.within_tolerance) << r.summary();
  const auto [a3, b3] = squares(3);
  const DiffResult r3 = compareImages(a3, b3);
  EXPECT_EQ(r3.differing_pixels, 120u);
  ASSERT_EQ(r3.blobs.size(), 2u) << r3.summary();
  EXPECT_EQ(r3.blobs[0].width(), 3);
  EXPECT_EQ(r3.blobs[0].height(), 20);
  EXPECT_FALSE(r3.within_tolerance);
}

TEST(ImageDiff, AntialiasingDetectorNeedsSlopeBetweenFlatRegions) {
  // 1-D ramp across a flat dark and a flat light region: the middle column is a blend.
  Image img(9, 5, 250);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 4; ++x) std::memset(img.at(x, y), 10, 3);
  for (int y = 0; y < 5; ++y) std::memset(img.at(4, y), 130, 3);
  Image other = img;
  for (int y = 0; y < 5; ++y) std::memset(other.at(4, y), 250, 3);  // edge moved in `other`
  // Column 4 of img has identical neighbours above/below only (2): it is a blend.
  EXPECT_TRUE(isAntialiasedPixel(img, other, 4, 2));
  // Inside the flat regions: many identical neighbours.
  EXPECT_FALSE(isAntialiasedPixel(img, other, 1, 2));
  EXPECT_FALSE(isAntialiasedPixel(img, other, 7, 2));
  // If both sides are textured in `other`, the edge is not confirmed there.
  Image noisy = other;
  std::mt19937 rng(7);
  for (auto& v : noisy.rgb) v = static_cast<std::uint8_t>(rng() & 0xff);
  EXPECT_FALSE(isAntialiasedPixel(img, noisy, 4, 2));

  // Corner of a mid-grey block between a dark and a bright region: it has a darker and a
  // brighter flat side, but 3 identical neighbours make it part of a region, not a blend.
  Image corner(8, 8, 250);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) std::memset(corner.at(x, y), x < 4 ? 130 : 10, 3);
  EXPECT_FALSE(isAntialiasedPixel(corner, corner, 3, 3));
  corner.at(2, 2)[0] = 131;  // now only 2 identical neighbours: a blend between the sides
  EXPECT_TRUE(isAntialiasedPixel(corner, corner, 3, 3));
  const std::uint8_t black[3] = {0, 0, 0}, white[3] = {255, 255, 255};
  EXPECT_NEAR(yiqDistance(black, white), 0.5053 * 255 * 255, 1.0);
  EXPECT_EQ(yiqDistance(white, white), 0.0);
  // 35215 is the largest distance: it is reached between two corners of the RGB cube.
  double largest = 0;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) {
      const std::uint8_t p[3] = {std::uint8_t(i & 1 ? 255 : 0), std::uint8_t(i & 2 ? 255 : 0),
                                 std::uint8_t(i & 4 ? 255 : 0)};
      const std::uint8_t q[3] = {std::uint8_t(j & 1 ? 255 : 0), std::uint8_t(j & 2 ? 255 : 0),
                                 std::uint8_t(j & 4 ? 255 : 0)};
      largest = std::max(largest, yiqDistance(p, q));
    }
  EXPECT_NEAR(largest, 35215.0, 2.0);
}

TEST(ImageDiff, SsimOfNoiseIsLowerAndDecreasesWithNoiseLevel) {
  const Image a = fromMat(smoothScene());
  EXPECT_EQ(meanSsimLuma(a, a), 1.0);
  std::mt19937 rng(42);
  double previous = 1.0;
  for (const double sigma : {2.0, 8.0, 32.0}) {
    std::normal_distribution<double> noise(0.0, sigma);
    Image b = a;
    for (auto& v : b.rgb) v = static_cast<std::uint8_t>(std::clamp(v + noise(rng), 0.0, 255.0));
    const double s = meanSsimLuma(a, b);
    EXPECT_LT(s, previous) << "sigma " << sigma;
    EXPECT_GT(s, -1.0);
    previous = s;
  }
  EXPECT_LT(previous, 0.5);  // sigma 32 destroys most structure
  // SSIM is symmetric.
  Image c = a;
  for (size_t i = 0; i < c.rgb.size(); i += 7) c.rgb[i] = static_cast<std::uint8_t>(255 - c.rgb[i]);
  EXPECT_NEAR(meanSsimLuma(a, c), meanSsimLuma(c, a), 1e-12);
}

TEST(ImageDiff, SsimMatchesClosedFormAndPlainLoopReference) {
  // Flat images: no variance, so SSIM = (2 mu_x mu_y + C1) / (mu_x^2 + mu_y^2 + C1).
  const Image flat_a(20, 12, 100), flat_b(20, 12, 120);
  const double c1 = (0.01 * 255) * (0.01 * 255);
  EXPECT_NEAR(meanSsimLuma(flat_a, flat_b),
              (2 * 100.0 * 120 + c1) / (100.0 * 100 + 120.0 * 120 + c1), 1e-9);
  // Textured images, including one smaller than the window.
  std::mt19937 rng(3);
  for (const auto& [w, h] : {std::pair{37, 23}, std::pair{7, 5}}) {
    Image a(w, h), b(w, h);
    for (size_t i = 0; i < a.rgb.size(); ++i) {
      a.rgb[i] = static_cast<std::uint8_t>(rng() % 256);
      b.rgb[i] =
          static_cast<std::uint8_t>(std::clamp<int>(a.rgb[i] + int(rng() % 61) - 30, 0, 255));
    }
    EXPECT_NEAR(meanSsimLuma(a, b), referenceSsim(a, b), 1e-9) << w << "x" << h;
  }
}

TEST(ImageDiff, PsnrMatchesClosedForm) {
  Image a(10, 10, 100), b(10, 10, 100);
  for (size_t i = 0; i < b.rgb.size(); ++i)
    b.rgb[i] = static_cast<std::uint8_t>(100 + (i % 2 ? 5 : -5));
  // MSE = 25 everywhere.
  EXPECT_NEAR(psnrDb(a, b), 10.0 * std::log10(255.0 * 255.0 / 25.0), 1e-9);
  EXPECT_TRUE(std::isinf(psnrDb(a, a)));
}

TEST(ImageDiff, SizeMismatchIsReportedNotThrown) {
  const Image a(40, 30, 128), b(30, 40, 128);
  DiffResult r;
  ASSERT_NO_THROW(r = compareImages(a, b));
  EXPECT_TRUE(r.size_mismatch);
  EXPECT_FALSE(r.identical);
  EXPECT_FALSE(r.within_tolerance);
  EXPECT_TRUE(r.diff_image.empty());
  EXPECT_NE(r.summary().find("expected 40x30, actual 30x40"), std::string::npos) << r.summary();
}

TEST(ImageDiff, TinyImagesAreCompared) {
  for (const auto& [w, h] : {std::pair{1, 1}, std::pair{1, 9}, std::pair{9, 1}, std::pair{2, 2}}) {
    Image a(w, h, 0), b(w, h, 0);
    b.rgb[0] = 255;
    const DiffResult r = compareImages(a, b);
    EXPECT_EQ(r.differing_pixels, 1u) << w << "x" << h;
    EXPECT_GE(r.ssim, -1.0);
    EXPECT_LT(r.ssim, 1.0);
    EXPECT_TRUE(compareImages(a, a).identical);
  }
}

TEST(ImageDiff, BadInputsThrowWithMessage) {
  const Image a(8, 8, 0);
  Image broken(8, 8, 0);
  broken.rgb.resize(10);
  EXPECT_THROW(compareImages(a, Image()), Error);
  try {
    compareImages(a, broken);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    EXPECT_NE(std::string(e.what()).find("actual image 8x8 holds 10 bytes"), std::string::npos)
        << e.what();
  }
  DiffOptions o;
  o.threshold = 1.5;
  EXPECT_THROW(compareImages(a, a, o), Error);
}

TEST(ImageDiff, ThresholdAndFractionGovernTheVerdict) {
  // A uniform brightness offset of 20 levels: luma distance 0.5053 * 20^2 = 202 < 352
  // (threshold 0.1) but > 35215 * 0.05^2 = 88 (threshold 0.05).
  Image a(32, 32, 100), b(32, 32, 120);
  DiffOptions o;
  EXPECT_EQ(compareImages(a, b, o).differing_pixels, 0u);
  EXPECT_TRUE(compareImages(a, b, o).within_tolerance);
  o.threshold = 0.05;
  EXPECT_EQ(compareImages(a, b, o).differing_pixels, 32u * 32u);
  EXPECT_FALSE(compareImages(a, b, o).within_tolerance);
  EXPECT_EQ(compareImages(a, b, o).blobs.size(), 1u);  // the whole image is one blob
  o.max_diff_fraction = 1.0;
  EXPECT_FALSE(compareImages(a, b, o).within_tolerance);
  o.blob_erosion = 0;
  EXPECT_TRUE(compareImages(a, b, o).within_tolerance);
  // SSIM criterion alone can reject: min_ssim above what this pair reaches.
  o.min_ssim = 1.0;
  EXPECT_FALSE(compareImages(a, b, o).within_tolerance);
}
