#pragma once
/// Lays parsed report markup out into pages of simple drawing operations (text runs, lines,
/// rectangles, images, plots). Knows nothing about libharu: text widths come from a
/// TextMeasure, so the layout can be tested and the PDF writer only replays the operations.
///
/// Coordinates: points (1/72 inch), origin at the page's top-left corner, y down.
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "report/pdf/markup.h"
#include "report/pdf/text_wrap.h"
#include "report/plot/canvas.h"
#include "report/plot/line_plot.h"

namespace skinbot::report {

/// Page geometry and type sizes. Defaults: A4 portrait, 20 mm side margins, 10 pt body text.
struct PageStyle {
  double page_width = 595.276;  ///< points (A4: 210 mm)
  double page_height = 841.89;  ///< points (A4: 297 mm)
  double margin_left = 56.69;   ///< points (20 mm)
  double margin_right = 56.69;
  double margin_top = 68.0;     ///< the running header sits inside the top margin
  double margin_bottom = 62.0;  ///< the footer sits inside the bottom margin
  double body_size = 10.0;      ///< points
  double line_spacing = 1.38;   ///< line height / font size
  bool number_sections = true;  ///< "1 Robot summary", "1.1 ..."
  std::string header_title;     ///< running header (left); empty: cover title or first "#"
  std::string footer_left;      ///< e.g. "skinbot 0.1.0"
};

/// Pixel size of an image referenced by the markup.
struct ImageSize {
  int width = 0;
  int height = 0;
};

struct TextOp {
  Point2 baseline_start;  ///< left end of the baseline
  std::string text;       ///< UTF-8, no markup
  PdfFont font = PdfFont::kRegular;
  double size = 10.0;
  Rgb colour;
};
struct LineOp {
  Point2 from, to;
  double width = 0.5;
  Rgb colour;
};
struct RectOp {
  DeviceRect rect;
  std::optional<Rgb> fill;
  std::optional<Rgb> stroke;
  double stroke_width = 0.5;
};
struct ImageOp {
  std::string path;  ///< as written in the markup (key into the image map)
  DeviceRect rect;
};
struct PlotOp {
  std::string name;  ///< key into the plot map
  DeviceRect rect;
  bool draw_title = true;
};
using PageOp = std::variant<TextOp, LineOp, RectOp, ImageOp, PlotOp>;

/// A bookmark: a numbered "##" (level 2) or "###" (level 3) heading and where it starts.
struct OutlineEntry {
  int level = 2;
  std::string text;  ///< plain text with its number, e.g. "2 Views"
  double y = 0.0;    ///< top of the heading on its page, points from the page top
};

/// One laid-out page.
struct LaidOutPage {
  std::vector<PageOp> ops;
  std::vector<OutlineEntry> outline;  ///< headings that start on this page, in order
  bool cover = false;                 ///< cover pages get no running header/footer
};

/// The report title: the first cover title, else the first "# " heading, else "" (plain
/// text, markup removed).
std::string documentTitle(const Markup& markup);

/// Lays `markup` out. `images` must hold every image path the markup uses and `plots` every
/// plot name (the PDF writer checks both first, with messages naming the template line); a
/// missing one here throws Error(kInternal). Plots are validated (Error(kBadInput) naming the
/// plot). Figures are numbered in order; tables with a "Table:" caption too. Running headers
/// ("title — section") and footers ("page N of M") are added to every page except covers
/// (which still count in N and M).
std::vector<LaidOutPage> layoutPages(const Markup& markup,
                                     const std::map<std::string, ImageSize>& images,
                                     const std::map<std::string, LinePlot>& plots,
                                     const TextMeasure& measure, const PageStyle& style);

}  // namespace skinbot::report
