#pragma once
/// Image comparison for golden-image tests: a byte-exact check first, then a perceptual
/// one (pixelmatch-style YIQ colour distance with anti-aliasing detection, plus SSIM and
/// PSNR on the whole image).
#include <cstddef>
#include <string>

#include "report/image.h"

namespace skinbot::report {

/// How two images are compared and what counts as "close enough".
///
/// Tolerance rule: two images of the same size are within tolerance when they are
/// byte-identical, or when BOTH criteria hold:
///   1. differing_fraction <= max_diff_fraction (pixel criterion; anti-aliased pixels
///      do not count when detect_antialiasing is on), and
///   2. ssim >= min_ssim (structural criterion; set min_ssim = -1 to switch it off,
///      since SSIM is never below -1).
/// Images of different sizes are never within tolerance.
struct DiffOptions {
  /// Per-pixel colour-distance threshold (pixelmatch's): a pixel differs when its YIQ
  /// distance (see yiqDistance; 35215 = largest possible) exceeds threshold^2 * 35215.
  /// Range [0, 1]; 0 flags every changed pixel. Default 0.1 (a pure grey-level change
  /// must exceed about 26 of 255 levels).
  double threshold = 0.1;
  /// Classify differing pixels that look like anti-aliased edge pixels in either image
  /// as "anti-aliasing" (yellow in the diff image) and leave them out of the count.
  bool detect_antialiasing = true;
  /// Largest fraction of differing pixels (differing / (width * height)) still within
  /// tolerance. Range [0, 1]. Default 0.001 (0.1 %).
  double max_diff_fraction = 0.001;
  /// Smallest mean SSIM (luma) still within tolerance. Range [-1, 1]; -1 disables the
  /// criterion. Default 0.99.
  double min_ssim = 0.99;
};

/// Outcome of compareImages. Counts and metrics refer to the expected image's grid.
struct DiffResult {
  bool identical = false;         ///< same size and byte-identical RGB data
  bool within_tolerance = false;  ///< see the rule on DiffOptions
  bool size_mismatch = false;     ///< expected and actual sizes differ (nothing compared)
  size_t differing_pixels = 0;    ///< pixels above the threshold, anti-aliased ones excluded
  size_t antialiased_pixels = 0;  ///< pixels above the threshold classified as anti-aliasing
  double differing_fraction = 0;  ///< differing_pixels / (width * height), in [0, 1]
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
  /// (255, 0, 0), anti-aliased ones yellow (255, 255, 0). Empty on size mismatch.
  Image diff_image;
  DiffOptions options;  ///< the options the comparison used (for the summary)

  /// One line without a trailing newline, starting with "identical", "within tolerance"
  /// or "DIFFERENT", followed by the counts and metrics in parentheses, e.g.
  /// "within tolerance (3 px = 0.0073%, SSIM=0.99912, PSNR=47.1 dB)".
  [[nodiscard]] std::string summary() const;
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
