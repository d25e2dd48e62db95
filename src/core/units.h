// Unit conversions used across the layers (one definition instead of one per file).
#pragma once

#include <numbers>

namespace skinbot {

/// Degrees per radian: an angle in rad times kRadToDeg is the angle in degrees.
inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;
/// Radians per degree: an angle in degrees times kDegToRad is the angle in rad.
inline constexpr double kDegToRad = std::numbers::pi / 180.0;

}  // namespace skinbot
