#pragma once
/// Parser for the image-diff tolerance strings used on the command line and in tests.
#include <string>

#include "report/imgdiff/image_diff.h"

namespace skinbot::report {

/// Parses a tolerance specification into DiffOptions, starting from `base` (keys that
/// are not given keep base's values). Accepted forms (whitespace around items ignored):
///   "0.001"        fraction of pixels allowed to differ (max_diff_fraction)
///   "0.5%"         the same as a percentage (0.5 % = 0.005)
///   "ssim:0.995"   min_ssim; "ssim:off" disables the SSIM criterion (min_ssim = -1)
///   "px:0.001,ssim:0.99,threshold:0.1,aa:on,blob:3"   comma-separated key:value items,
///                  keys px (fraction or percentage), ssim ([-1, 1] or off),
///                  threshold ([0, 1]), aa (on/off/1/0/true/false), blob (the erosion
///                  size: odd whole number in [1, 99], or off), each at most once.
/// Throws Error(kBadInput) naming the offending item and the expected syntax on an
/// empty string, an unknown or repeated key, a malformed number or a value out of range.
DiffOptions parseTolerance(const std::string& spec, const DiffOptions& base = {});

}  // namespace skinbot::report
