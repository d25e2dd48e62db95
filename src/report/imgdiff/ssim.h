#pragma once
/// Full-image similarity metrics: mean SSIM on luma and PSNR on RGB.
#include "report/image.h"

namespace skinbot::report {

/// Mean structural similarity (Wang et al. 2004) of the luma channels
/// (Y = 0.299 R + 0.587 G + 0.114 B, 0..255) of two same-size RGB images, using a
/// Gaussian window of 11 x 11 px with sigma 1.5 px, C1 = (0.01 * 255)^2 and
/// C2 = (0.03 * 255)^2; the local statistics at the border use mirrored pixels, so every
/// pixel contributes and images smaller than the window still get a value.
/// Output in [-1, 1]; exactly 1 for identical images.
/// Throws Error(kBadInput) when the sizes differ or an image is empty.
double meanSsimLuma(const Image& a, const Image& b);

/// Peak signal-to-noise ratio 10 log10(255^2 / MSE) in dB, MSE over all RGB samples of
/// two same-size images; +infinity when they are identical.
/// Throws Error(kBadInput) when the sizes differ or an image is empty.
double psnrDb(const Image& a, const Image& b);

}  // namespace skinbot::report
