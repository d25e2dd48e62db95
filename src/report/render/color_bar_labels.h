#pragma once
/// The numbers, unit and quantity of a colour bar, drawn next to the strip the renderer draws
/// (render::Renderer calls drawColorBarLabels on every frame with a colour bar).
#include <string>
#include <vector>

#include "report/image.h"
#include "report/render/scene.h"

namespace skinbot::report::render {

/// Tick values and labels of a colour bar over [min, max] (values in `unit`, an SI unit).
struct ColorBarTicks {
  std::vector<double> values;       ///< tick values in `unit`, increasing, inside [min, max]
  std::vector<std::string> labels;  ///< the values in display_unit, same decimals for all
  std::string display_unit;         ///< `unit` with the SI prefix chosen for the range ("kPa")
  double display_factor = 1.0;      ///< value in display_unit = value / display_factor
};

/// 1-2-5 ticks inside [min, max] (at most max_ticks, >= 2), in one SI prefix chosen by
/// formatQuantity's rule for max(|min|, |max|) (e.g. Pa up to 1e5 -> kPa). `unit` "" gives
/// plain numbers. Throws Error(kBadInput) for a non-finite range, min > max or max_ticks < 2.
ColorBarTicks colorBarTicks(double min, double max, const std::string& unit, int max_ticks = 8);

/// The caption above the bar: "quantity (display_unit)", "quantity", "(display_unit)" or "".
std::string colorBarCaption(const std::string& quantity, const std::string& display_unit);

/// Cap height (px) of the colour-bar text in an image `height` px high: 2.1 % of it, at least
/// 7 px and at most 16 px.
double colorBarTextHeight(int height);

/// Draws, into `image` (the render the legend belongs to), a tick mark and a label to the left
/// of the strip at every tick of colorBarTicks(legend.min, legend.max, legend.unit) and the
/// caption above the strip (right-aligned to it; in two lines when one does not fit), each on
/// a translucent white backing. Nothing is drawn for an empty legend rectangle.
void drawColorBarLabels(Image* image, const ColorBarLegend& legend);

}  // namespace skinbot::report::render
