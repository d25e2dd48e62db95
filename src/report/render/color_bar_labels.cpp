#include "report/render/color_bar_labels.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/error.h"
#include "report/format_quantity.h"
#include "report/plot/nice_ticks.h"
#include "report/render/overlay_text.h"

namespace skinbot::report::render {
namespace {

// The unit formatQuantity writes for a magnitude, and the factor it divided by: "500 kPa" ->
// ("kPa", 1e3). The factor is a power of 1000 (exactly 1 for units without prefixes).
std::pair<std::string, double> displayUnit(double magnitude, const std::string& unit) {
  if (unit.empty() || !(magnitude > 0)) return {unit, 1.0};
  const std::string text = formatQuantity(magnitude, unit, 3);
  size_t i = 0;
  while (i < text.size() &&
         (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.' || text[i] == '-'))
    ++i;
  const double shown = std::atof(text.substr(0, i).c_str());
  while (i < text.size() && text[i] == ' ') ++i;
  const std::string written = text.substr(i);
  if (!(shown > 0) || written.empty()) return {unit, 1.0};
  const double factor = std::pow(1000.0, std::round(std::log10(magnitude / shown) / 3.0));
  return {written, factor};
}

void drawLine(Image* img, int x0, int x1, int y, const std::uint8_t* c) {
  if (y < 0 || y >= img->height) return;
  for (int x = std::max(x0, 0); x <= std::min(x1, img->width - 1); ++x)
    std::memcpy(img->at(x, y), c, 3);
}

}  // namespace

ColorBarTicks colorBarTicks(double min, double max, const std::string& unit, int max_ticks) {
  if (!std::isfinite(min) || !std::isfinite(max) || min > max)
    throwBadInput("colorBarTicks: range [" + std::to_string(min) + ", " + std::to_string(max) +
                  "] must be finite with min <= max");
  if (max_ticks < 2)
    throwBadInput("colorBarTicks: max_ticks must be >= 2, got " + std::to_string(max_ticks));
  ColorBarTicks t;
  std::tie(t.display_unit, t.display_factor) =
      displayUnit(std::max(std::abs(min), std::abs(max)), unit);
  NiceTicksOptions o;
  o.min_ticks = 2;
  o.max_ticks = max_ticks;
  o.target_ticks = std::min(6, max_ticks);
  const AxisTicks a = niceTicks(min / t.display_factor, max / t.display_factor, true, o);
  for (size_t i = 0; i < a.values.size(); ++i) {
    t.values.push_back(a.values[i] * t.display_factor);
    t.labels.push_back(a.labels[i]);
  }
  return t;
}

std::string colorBarCaption(const std::string& quantity, const std::string& display_unit) {
  if (display_unit.empty()) return quantity;
  if (quantity.empty()) return "(" + display_unit + ")";
  return quantity + " (" + display_unit + ")";
}

double colorBarTextHeight(int height) { return std::clamp(0.021 * height, 7.0, 16.0); }

void drawColorBarLabels(Image* image, const ColorBarLegend& legend) {
  if (legend.x1 <= legend.x0 || legend.y1 <= legend.y0) return;
  const double th = colorBarTextHeight(image->height);
  const int bar_h = legend.y1 - legend.y0;
  const int max_ticks = std::clamp(static_cast<int>(bar_h / (2.2 * th)), 2, 8);
  const ColorBarTicks ticks = colorBarTicks(legend.min, legend.max, legend.unit, max_ticks);
  TextStyle style;
  style.height_px = th;
  style.align = TextAlign::kRight;
  style.backing_opacity = 0.65;
  const std::uint8_t dark[3] = {60, 62, 66};
  const int tick_len = std::max(3, static_cast<int>(std::lround(th / 3)));
  const double span = legend.max - legend.min;
  for (size_t i = 0; i < ticks.values.size(); ++i) {
    const double f = span > 0 ? (ticks.values[i] - legend.min) / span : 0.5;
    const int y = static_cast<int>(std::lround(legend.y1 - 1 - f * (bar_h - 1)));
    drawLine(image, legend.x0 - 1 - tick_len, legend.x0 - 2, y, dark);
    drawText(image, ticks.labels[i], legend.x0 - tick_len - 4,
             y + static_cast<int>(std::lround(th / 2)), style);
  }
  const std::string caption = colorBarCaption(legend.quantity, ticks.display_unit);
  if (caption.empty()) return;
  const int gap = static_cast<int>(std::lround(0.8 * th));
  const int right = legend.x1;
  if (measureText(caption, style).width <= right - 2 || legend.quantity.empty() ||
      ticks.display_unit.empty()) {
    drawText(image, caption, right, legend.y0 - gap, style);
  } else {  // "quantity" over "(unit)"
    const int line = static_cast<int>(std::lround(1.6 * th));
    drawText(image, legend.quantity, right, legend.y0 - gap - line, style);
    drawText(image, "(" + ticks.display_unit + ")", right, legend.y0 - gap, style);
  }
}

}  // namespace skinbot::report::render
