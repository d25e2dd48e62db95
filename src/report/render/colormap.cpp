#include "report/render/colormap.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <span>

#include "core/error.h"

namespace skinbot::report::render {
namespace {

using Rgb8 = std::array<int, 3>;

// Evenly spaced samples of the maps (8-bit sRGB).
constexpr Rgb8 kViridis[] = {{68, 1, 84},    {72, 40, 120},  {62, 74, 137},  {49, 104, 142},
                             {38, 130, 142}, {31, 158, 137}, {53, 183, 121}, {109, 205, 89},
                             {180, 222, 44}, {253, 231, 37}};
constexpr Rgb8 kInferno[] = {{0, 0, 4},      {27, 12, 66},   {75, 12, 107},  {120, 28, 109},
                             {165, 44, 96},  {207, 68, 70},  {237, 105, 37}, {251, 154, 6},
                             {247, 208, 60}, {252, 255, 164}};
constexpr Rgb8 kCoolWarm[] = {
    {59, 76, 192}, {141, 176, 254}, {221, 221, 221}, {244, 154, 123}, {180, 4, 38}};

std::span<const Rgb8> anchors(ColorMap map) {
  switch (map) {
    case ColorMap::kViridis:
      return kViridis;
    case ColorMap::kInferno:
      return kInferno;
    case ColorMap::kCoolWarm:
      return kCoolWarm;
  }
  throwInternal("colorMapRgb: unknown colour map");
}

}  // namespace

ColorMap parseColorMap(std::string_view name) {
  if (name == "viridis") return ColorMap::kViridis;
  if (name == "inferno") return ColorMap::kInferno;
  if (name == "coolwarm") return ColorMap::kCoolWarm;
  throwBadInput("unknown colour map '" + std::string(name) +
                "' (expected one of: viridis, inferno, coolwarm)");
}

std::string colorMapName(ColorMap map) {
  switch (map) {
    case ColorMap::kViridis:
      return "viridis";
    case ColorMap::kInferno:
      return "inferno";
    case ColorMap::kCoolWarm:
      return "coolwarm";
  }
  throwInternal("colorMapName: unknown colour map");
}

Vec3 colorMapRgb(ColorMap map, double t) {
  const std::span<const Rgb8> a = anchors(map);
  if (!(t > 0.0)) t = 0.0;  // also catches NaN
  if (t > 1.0) t = 1.0;
  const double x = t * static_cast<double>(a.size() - 1);
  const size_t i = std::min(static_cast<size_t>(x), a.size() - 2);
  const double w = x - static_cast<double>(i);
  Vec3 c;
  for (int k = 0; k < 3; ++k) c[k] = ((1.0 - w) * a[i][k] + w * a[i + 1][k]) / 255.0;
  return c;
}

}  // namespace skinbot::report::render
