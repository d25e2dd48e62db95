#include "report/imgdiff/image_diff.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.h"
#include "report/imgdiff/antialiasing.h"
#include "report/imgdiff/ssim.h"

namespace skinbot::report {
namespace {

constexpr double kMaxYiqDistance = 35215.0;  // black vs white
constexpr std::uint8_t kRed[3] = {255, 0, 0};
constexpr std::uint8_t kYellow[3] = {255, 255, 0};
constexpr std::uint8_t kMagenta[3] = {255, 0, 255};
constexpr size_t kBlobsInSummary = 5;

void checkImage(const Image& image, const char* which) {
  if (image.empty())
    throwBadInput(std::string("compareImages: ") + which + " image is empty (" +
                  std::to_string(image.width) + "x" + std::to_string(image.height) + ")");
  if (image.width < 0 || image.height < 0 ||
      image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3)
    throwBadInput(std::string("compareImages: ") + which + " image " + std::to_string(image.width) +
                  "x" + std::to_string(image.height) + " holds " +
                  std::to_string(image.rgb.size()) + " bytes, expected width*height*3");
}

void checkRange(double value, double lo, double hi, const char* name) {
  if (!(value >= lo && value <= hi))
    throwBadInput(std::string("compareImages: option ") + name + " = " + std::to_string(value) +
                  " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

// Faded grey version of pixel p: its luma blended 10 % over white, as pixelmatch draws
// unchanged pixels, so the coloured marks stand out.
void writeFaded(const std::uint8_t* p, std::uint8_t* out) {
  const double v = 255.0 + (yiqLuma(p) - 255.0) * 0.1;
  const auto g = static_cast<std::uint8_t>(std::lround(v));
  out[0] = out[1] = out[2] = g;
}

void writeColour(const std::uint8_t* c, std::uint8_t* out) {
  out[0] = c[0], out[1] = c[1], out[2] = c[2];
}

std::string formatDouble(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string formatPsnr(double psnr) {
  return std::isinf(psnr) ? std::string("inf") : formatDouble("%.1f", psnr) + " dB";
}

std::string formatPercent(double fraction) { return formatDouble("%.4g", 100.0 * fraction) + "%"; }

// A 1-px rectangle outline from (x0, y0) to (x1, y1) inclusive, clipped to the image.
void drawFrame(Image& img, int x0, int y0, int x1, int y1, const std::uint8_t* colour) {
  const auto put = [&](int x, int y) {
    if (x >= 0 && y >= 0 && x < img.width && y < img.height) writeColour(colour, img.at(x, y));
  };
  for (int x = x0; x <= x1; ++x) put(x, y0), put(x, y1);
  for (int y = y0; y <= y1; ++y) put(x0, y), put(x1, y);
}

std::string range(int lo, int hi) {
  return lo == hi ? std::to_string(lo) : std::to_string(lo) + "-" + std::to_string(hi);
}

}  // namespace

std::string DiffResult::blobText(size_t i) const {
  const DiffBlob& b = blobs.at(i);
  return std::to_string(b.width()) + "x" + std::to_string(b.height()) + " px, " +
         std::to_string(b.pixels) + " px at x " + range(b.x0, b.x1) + ", y " + range(b.y0, b.y1);
}

std::string DiffResult::summary() const {
  if (size_mismatch)
    return "DIFFERENT (size mismatch: expected " + std::to_string(width) + "x" +
           std::to_string(height) + ", actual " + std::to_string(actual_width) + "x" +
           std::to_string(actual_height) + ")";
  if (identical) return "identical";
  std::string metrics = std::to_string(differing_pixels) +
                        " px = " + formatPercent(differing_fraction) +
                        ", SSIM=" + formatDouble("%.5f", ssim) + ", PSNR=" + formatPsnr(psnr_db);
  if (antialiased_pixels > 0)
    metrics += ", " + std::to_string(antialiased_pixels) + " anti-aliased px ignored";
  if (within_tolerance) return "within tolerance (" + metrics + ")";
  std::string why;
  if (!blobs.empty()) {
    const std::string k = std::to_string(options.blob_erosion);
    why += "; " + std::to_string(blobs.size()) + (blobs.size() == 1 ? " blob (" : " blobs (") + k +
           "x" + k + " erosion): ";
    for (size_t i = 0; i < blobs.size() && i < kBlobsInSummary; ++i)
      why += (i ? "; " : "") + blobText(i);
    if (blobs.size() > kBlobsInSummary)
      why += "; +" + std::to_string(blobs.size() - kBlobsInSummary) + " more";
  }
  if (differing_fraction > options.max_diff_fraction)
    why += "; pixels over limit " + formatPercent(options.max_diff_fraction);
  if (ssim < options.min_ssim)
    why += "; SSIM under minimum " + formatDouble("%.5g", options.min_ssim);
  return "DIFFERENT (" + metrics + why + ")";
}

DiffResult compareImages(const Image& expected, const Image& actual, const DiffOptions& options) {
  checkImage(expected, "expected");
  checkImage(actual, "actual");
  checkRange(options.threshold, 0.0, 1.0, "threshold");
  checkRange(options.max_diff_fraction, 0.0, 1.0, "max_diff_fraction");
  checkRange(options.min_ssim, -1.0, 1.0, "min_ssim");
  if (options.blob_erosion < 0 || (options.blob_erosion > 0 && options.blob_erosion % 2 == 0))
    throwBadInput("compareImages: option blob_erosion = " + std::to_string(options.blob_erosion) +
                  " must be 0 (off) or odd and >= 1");

  DiffResult r;
  r.options = options;
  r.width = expected.width;
  r.height = expected.height;
  r.actual_width = actual.width;
  r.actual_height = actual.height;
  if (expected.width != actual.width || expected.height != actual.height) {
    r.size_mismatch = true;
    r.differing_pixels = static_cast<size_t>(expected.width) * expected.height;
    r.differing_fraction = 1.0;
    return r;
  }

  const size_t n_pixels = static_cast<size_t>(expected.width) * expected.height;
  r.diff_image = Image(expected.width, expected.height);
  if (expected.rgb == actual.rgb) {  // fast path: byte-exact
    for (size_t i = 0; i < n_pixels; ++i)
      writeFaded(&expected.rgb[3 * i], &r.diff_image.rgb[3 * i]);
    r.identical = true;
    r.within_tolerance = true;
    r.ssim = 1.0;
    r.psnr_db = std::numeric_limits<double>::infinity();
    return r;
  }

  const double max_distance = kMaxYiqDistance * options.threshold * options.threshold;
  std::vector<std::uint8_t> mask(n_pixels, 0);  // differing pixels (red), for the blobs
  for (int y = 0; y < expected.height; ++y) {
    for (int x = 0; x < expected.width; ++x) {
      const std::uint8_t* e = expected.at(x, y);
      const std::uint8_t* a = actual.at(x, y);
      std::uint8_t* out = r.diff_image.at(x, y);
      const bool same = e[0] == a[0] && e[1] == a[1] && e[2] == a[2];
      if (same || yiqDistance(e, a) <= max_distance) {
        writeFaded(e, out);
      } else if (options.detect_antialiasing && (isAntialiasedPixel(expected, actual, x, y) ||
                                                 isAntialiasedPixel(actual, expected, x, y))) {
        writeColour(kYellow, out);
        ++r.antialiased_pixels;
      } else {
        writeColour(kRed, out);
        ++r.differing_pixels;
        mask[static_cast<size_t>(y) * expected.width + x] = 1;
      }
    }
  }
  r.differing_fraction = double(r.differing_pixels) / double(n_pixels);
  if (options.blob_erosion > 0 && r.differing_pixels > 0) {
    r.blobs = findBlobs(mask, expected.width, expected.height, options.blob_erosion);
    for (const DiffBlob& b : r.blobs)
      drawFrame(r.diff_image, b.x0 - 2, b.y0 - 2, b.x1 + 2, b.y1 + 2, kMagenta);
  }
  r.ssim = meanSsimLuma(expected, actual);
  r.psnr_db = psnrDb(expected, actual);
  r.within_tolerance = r.blobs.empty() && r.differing_fraction <= options.max_diff_fraction &&
                       r.ssim >= options.min_ssim;
  return r;
}

}  // namespace skinbot::report
