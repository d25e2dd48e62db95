#pragma once
/// Colour maps for scalar fields on meshes (stress, strain, distance) and colour bars.
#include <string>
#include <string_view>

#include "core/types.h"

namespace skinbot::report::render {

/// Available colour maps.
enum class ColorMap {
  kViridis,   ///< perceptually uniform, dark purple (min) -> yellow (max); the default
  kInferno,   ///< perceptually uniform, black (min) -> pale yellow (max); for magnitudes/stress
  kCoolWarm,  ///< diverging blue (min) -> light grey (mid) -> red (max); for signed stress
};

/// Parses "viridis", "inferno" or "coolwarm" (case-sensitive).
/// Throws Error(kBadInput) naming the value and the accepted names otherwise.
ColorMap parseColorMap(std::string_view name);

/// The lower-case name parseColorMap accepts for `map`.
std::string colorMapName(ColorMap map);

/// Colour of `map` at t (clamped to [0, 1]; NaN maps to 0) as sRGB components in [0, 1].
/// Piecewise-linear through evenly spaced anchor colours of the published maps (accurate to a
/// few 8-bit levels), so it is cheap and exactly reproducible.
Vec3 colorMapRgb(ColorMap map, double t);

}  // namespace skinbot::report::render
