#pragma once
/// Image comparison for golden-image tests: a byte-exact check first, then a perceptual
/// one (pixelmatch-style YIQ colour distance with anti-aliasing detection, compact blobs of
/// differing pixels, plus SSIM and PSNR on the whole image).
#include <cstddef>
#include <string>
#include <vector>

#include "report/image.h"
#include "report/imgdiff/blobs.h"

namespace skinbot::report {

/// How two images are compared and what counts as "close enough".
///
/// Tolerance rule: two images of the same size are within tolerance when they are
/// byte-identical, or when ALL criteria hold:
///   1. no blob (blob criterion, see blob_erosion): the mask of differing pixels
///      (anti-aliased pixels left out when detect_antialiasing is on), eroded by a
///      blob_erosion x blob_erosion square, is empty. Any compact patch of at least
///      3 x 3 differing pixels (a marker, a dot, a label) fails at any image size, while
///      scattered pixels, JPEG-level noise and one- or two-pixel-wide edge shifts pass;
///   2. differing_fraction <= max_diff_fraction (a net for diffuse changes spread over
///      the whole image without any compact patch);
///   3. ssim >= min_ssim (structural criterion; off by default, since a one-pixel shift of
///      every edge lowers SSIM far more than a real local change does).
/// Images of different sizes are never within tolerance.
struct DiffOptions {
  /// Per-pixel colour-distance threshold (pixelmatch's): a pixel differs when its YIQ
  /// distance (see yiqDistance; 35215 = largest possible) exceeds threshold^2 * 35215.
  /// Range [0, 1]; 0 flags every changed pixel. Default 0.1 (a pure grey-level change
  /// must exceed about 26 of 255 levels).
  double threshold = 0.1;
  /// Classify differing pixels that look like anti-aliased edge pixels in either image
  /// as "anti-aliasing" (yellow in the diff image) and leave them out of the count and of
  /// the blob mask.
  bool detect_antialiasing = true;
  /// Side (px) of the square that erodes the mask of differing pixels before blobs are
  /// looked for: odd, >= 1 (1 = every differing pixel is a blob), or 0 to switch the blob
  /// criterion off. Default 3: a blob needs a 3 x 3 patch of differing pixels.
  int blob_erosion = 3;
  /// Largest fraction of differing pixels (differing / (width * height)) still within
  /// tolerance. Range [0, 1]. Default 0.05 (5 %): a net for changes spread everywhere
  /// (noise, dithering) that leave no blob; anti-aliasing jitter of a small image with
  /// much text and many edges reached 1.8 % in the tests, so the net is not tighter.
  double max_diff_fraction = 0.05;
  /// Smallest mean SSIM (luma) still within tolerance. Range [-1, 1]; -1 (the default)
  /// disables the criterion (SSIM is never below -1); e.g. 0.99 enables it.
  double min_ssim = -1.0;
};

/// Outcome of compareImages. Counts and metrics refer to the expected image's grid.
struct DiffResult {
  bool identical = false;         ///< same size and byte-identical RGB data
  bool within_tolerance = false;  ///< see the rule on DiffOptions
  bool size_mismatch = false;     ///< expected and actual sizes differ (nothing compared)
  size_t differing_pixels = 0;    ///< pixels above the threshold, anti-aliased ones excluded
  size_t antialiased_pixels = 0;  ///< pixels above the threshold classified as anti-aliasing
  double differing_fraction = 0;  ///< differing_pixels / (width * height), in [0, 1]
  /// Connected components of differing pixels that survive the blob erosion, largest
  /// first (empty when the blob criterion is off or nothing survives).
  std::vector<DiffBlob> blobs;
  /// Mean SSIM of the luma channels (Gaussian window 11 px, sigma 1.5 px, K1 = 0.01,
  /// K2 = 0.03, L = 255), in [-1, 1]; 1 for identical images, 0 on size mismatch.
  double ssim = 0;
  /// Peak signal-to-noise ratio over all RGB samples in dB (peak 255); +infinity for
  /// identical images, 0 on size mismatch.
  double psnr_db = 0;
  int width = 0;          ///< expected image width in pixels
  int height = 0;         ///< expected image height in pixels
  int actual_width = 0;   ///< actual image width in pixels
  int actual_height = 0;  ///< actual image height in pixels
  /// Visual diff, width x height: a faded grey copy of `expected`, differing pixels red
  /// (255, 0, 0), anti-aliased ones yellow (255, 255, 0), and each blob framed by a
  /// magenta (255, 0, 255) rectangle 2 px outside its bounding box. Empty on size mismatch.
  Image diff_image;
  DiffOptions options;  ///< the options the comparison used (for the summary)

  /// One line without a trailing newline, starting with "identical", "within tolerance"
  /// or "DIFFERENT", followed by the counts and metrics in parentheses, e.g.
  /// "within tolerance (3 px = 0.0073%, SSIM=0.99912, PSNR=47.1 dB)" or
  /// "DIFFERENT (49 px = 0.0053%, SSIM=0.99990, PSNR=58.2 dB; 1 blob (3x3 erosion):
  /// 7x7 px, 49 px at x 600-606, y 300-306)"; at most 5 blobs are listed, then "+N more".
  [[nodiscard]] std::string summary() const;
  /// "7x7 px, 49 px at x 600-606, y 300-306" for blob i (0-based, i < blobs.size()).
  [[nodiscard]] std::string blobText(size_t i) const;
};

/// Compares `actual` against `expected`.
///
/// Inputs: two 8-bit RGB images (top row first); `options` as documented above.
/// Output: a DiffResult. Sizes that differ give size_mismatch = true and
/// within_tolerance = false (no exception). Byte-identical images take a fast path
/// (no per-pixel metrics are computed: ssim = 1, psnr_db = +inf, diff_image = faded
/// copy).
/// Throws Error(kBadInput) when an image is empty or its rgb buffer does not hold
/// width * height * 3 bytes, or when an option lies outside its documented range.
DiffResult compareImages(const Image& expected, const Image& actual,
                         const DiffOptions& options = {});

}  // namespace skinbot::report
