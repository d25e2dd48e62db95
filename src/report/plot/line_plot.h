#pragma once
/// Line plots (torque curves with limit lines, joint angles, COM and COP traces) for PDF
/// reports and PNG figures.
///
/// Why hand-written: Debian's plotting libraries were checked first. PLplot (libplplot-dev)
/// has a libharu "pdf" driver, but it creates and owns its own HPDF document and pages, so it
/// cannot draw into a page of the report that skinbot lays out (figures must sit between
/// paragraphs, with our fonts and captions); its raster drivers need cairo/Qt/X devices and
/// would give a second, different look. MathGL (libmgl-dev) renders to its own bitmap or
/// EPS/SVG/TeX files and is a large dependency for axes, ticks and a legend. The layout below
/// is computed once in device space and drawn through report::Canvas (canvas.h), which has a
/// libharu back-end (pdf/haru_canvas.h, vector output on a report page) and an OpenCV raster
/// back-end (line_plot_png.h), so both show the same figure.
#include <optional>
#include <string>
#include <vector>

#include "report/plot/canvas.h"
#include "report/plot/nice_ticks.h"

namespace skinbot::report {

/// One curve y(x). x and y have the same length (>= 1), all values finite.
struct Series {
  std::string name;           ///< legend entry (empty: not in the legend)
  std::vector<double> x;      ///< abscissae, any order (drawn in the given order)
  std::vector<double> y;      ///< ordinates
  std::optional<Rgb> colour;  ///< unset: next colour of the Okabe-Ito palette
  bool dashed = false;
  double line_width = 1.0;  ///< relative to the style's base line width, > 0
};

/// A horizontal reference line across the whole plot, e.g. a motor torque limit.
struct HLine {
  double y = 0.0;     ///< in data units, finite
  std::string label;  ///< drawn above the line at the right end (empty: none)
  Rgb colour{200, 0, 0};
  bool dashed = true;
};

/// A 2D line plot. Units belong in the axis labels, e.g. "torque (N·m)".
struct LinePlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<Series> series;
  std::vector<HLine> hlines;
  std::optional<double> x_min, x_max;  ///< fixed x range (both or neither)
  std::optional<double> y_min, y_max;  ///< fixed y range (both or neither)
  bool legend = true;                  ///< draw a legend of the named series
};

/// The colour-blind-safe palette (Okabe & Ito 2008, yellow left out: too light on white).
/// `i` wraps around.
Rgb paletteColour(size_t i);

/// Checks a plot: every series non-empty, x/y of equal length, all values finite, fixed
/// ranges given in pairs with min < max, line widths > 0. Throws Error(kBadInput) naming the
/// plot (its title) and the series or line at fault.
void validateLinePlot(const LinePlot& plot);

/// Sizes of the plot elements in device units (points on a PDF page, pixels in a PNG).
struct PlotStyle {
  double font_size = 8.0;   ///< tick labels; axis labels 1.1x, title 1.25x (bold)
  double line_width = 1.2;  ///< series width for Series::line_width == 1
  double pad = 4.0;         ///< spacing between elements
  bool draw_title = true;   ///< false when a figure caption shows the title instead
};

/// One legend entry.
struct LegendEntry {
  std::string text;
  Stroke stroke;
  Point2 sample_from, sample_to;  ///< the short line sample
  Point2 text_anchor;             ///< baseline start of the text
};

/// Everything needed to draw a plot, in device space.
struct LinePlotLayout {
  DeviceRect area;             ///< the whole figure
  DeviceRect frame;            ///< the data frame; data maps onto it
  AxisTicks x_ticks, y_ticks;  ///< axis ranges are [ticks.lo, ticks.hi]
  std::vector<Rgb> colours;    ///< resolved colour per series
  std::optional<Point2> title_anchor;
  std::optional<Point2> x_label_anchor;
  std::optional<Point2> y_label_anchor;  ///< for vertical text
  double tick_label_gap = 0.0;
  std::optional<DeviceRect> legend_box;  ///< set when the legend sits inside the frame
  std::vector<LegendEntry> legend;       ///< entries (inside the box, or in rows below)
  PlotStyle style;

  /// Data x to device x; x_ticks.lo maps to frame.left, x_ticks.hi to frame.right().
  [[nodiscard]] double toDeviceX(double x) const;
  /// Data y to device y; y_ticks.lo maps to frame.bottom(), y_ticks.hi to frame.top.
  [[nodiscard]] double toDeviceY(double y) const;
};

/// Computes the layout of `plot` inside `area`. `measure` supplies text widths (only
/// textWidth is called). The y range includes the hlines unless fixed. The legend goes into
/// a frame corner that covers (almost) no data and no limit line or its label; when there is
/// none, or more than 6 entries, it goes below the x-axis label in rows. Validates the plot.
LinePlotLayout layoutLinePlot(const LinePlot& plot, const DeviceRect& area, const Canvas& measure,
                              const PlotStyle& style = {});

/// Draws `plot` with a layout from layoutLinePlot on `canvas`.
void drawLinePlot(const LinePlot& plot, const LinePlotLayout& layout, Canvas& canvas);

}  // namespace skinbot::report
