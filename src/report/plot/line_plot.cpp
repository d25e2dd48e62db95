#include "report/plot/line_plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace skinbot::report {
namespace {

std::string plotName(const LinePlot& plot) {
  return plot.title.empty() ? std::string("line plot (untitled)")
                            : "line plot '" + plot.title + "'";
}

std::string seriesName(const LinePlot& plot, size_t i) {
  const Series& s = plot.series[i];
  return "series " + std::to_string(i) + (s.name.empty() ? "" : " '" + s.name + "'") + " of " +
         plotName(plot);
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  [[nodiscard]] bool empty() const { return lo > hi; }
};

/// "-1.5" -> "−1.5" (a minus sign, not a hyphen; the raster back-end maps it back).
std::string typographicMinus(const std::string& label) {
  return !label.empty() && label[0] == '-' ? "\u2212" + label.substr(1) : label;
}

constexpr Rgb kGrid{228, 228, 228};
constexpr Rgb kFrame{110, 110, 110};
constexpr Rgb kText{40, 40, 40};
constexpr Rgb kLegendBorder{190, 190, 190};

}  // namespace

Rgb paletteColour(size_t i) {
  static constexpr std::array<Rgb, 7> kOkabeIto = {{{0, 114, 178},
                                                    {213, 94, 0},
                                                    {0, 158, 115},
                                                    {204, 121, 167},
                                                    {230, 159, 0},
                                                    {86, 180, 233},
                                                    {0, 0, 0}}};
  return kOkabeIto[i % kOkabeIto.size()];
}

void validateLinePlot(const LinePlot& plot) {
  if (plot.series.empty()) throwBadInput(plotName(plot) + " has no series");
  for (size_t i = 0; i < plot.series.size(); ++i) {
    const Series& s = plot.series[i];
    if (s.x.size() != s.y.size())
      throwBadInput(seriesName(plot, i) + ": x has " + std::to_string(s.x.size()) +
                    " values but y has " + std::to_string(s.y.size()));
    if (s.x.empty()) throwBadInput(seriesName(plot, i) + " has no points");
    for (size_t k = 0; k < s.x.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k]))
        throwBadInput(seriesName(plot, i) + ": point " + std::to_string(k) + " is not finite (x=" +
                      std::to_string(s.x[k]) + ", y=" + std::to_string(s.y[k]) + ")");
    }
    if (!(s.line_width > 0.0) || !std::isfinite(s.line_width))
      throwBadInput(seriesName(plot, i) + ": line_width must be > 0");
  }
  for (size_t i = 0; i < plot.hlines.size(); ++i)
    if (!std::isfinite(plot.hlines[i].y))
      throwBadInput("horizontal line " + std::to_string(i) +
                    (plot.hlines[i].label.empty() ? "" : " '" + plot.hlines[i].label + "'") +
                    " of " + plotName(plot) + " is not at a finite y");
  auto checkPair = [&](const std::optional<double>& a, const std::optional<double>& b,
                       const char* axis) {
    if (a.has_value() != b.has_value())
      throwBadInput(plotName(plot) + ": fixed " + axis + " range needs both min and max");
    if (a && !(std::isfinite(*a) && std::isfinite(*b) && *a < *b))
      throwBadInput(plotName(plot) + ": fixed " + axis + " range must be finite with min < max");
  };
  checkPair(plot.x_min, plot.x_max, "x");
  checkPair(plot.y_min, plot.y_max, "y");
}

double LinePlotLayout::toDeviceX(double x) const {
  return frame.left + (x - x_ticks.lo) / (x_ticks.hi - x_ticks.lo) * frame.width;
}

double LinePlotLayout::toDeviceY(double y) const {
  return frame.bottom() - (y - y_ticks.lo) / (y_ticks.hi - y_ticks.lo) * frame.height;
}

LinePlotLayout layoutLinePlot(const LinePlot& plot, const DeviceRect& area, const Canvas& measure,
                              const PlotStyle& style) {
  validateLinePlot(plot);
  LinePlotLayout L;
  L.area = area;
  L.style = style;
  const double fs = style.font_size, label_fs = 1.1 * fs, title_fs = 1.25 * fs;
  const double pad = style.pad;

  Range xr, yr;
  for (const Series& s : plot.series) {
    for (double v : s.x) xr.add(v);
    for (double v : s.y) yr.add(v);
  }
  for (const HLine& h : plot.hlines) yr.add(h.y);

  // y: covering ticks over the data widened by 4% per side; x: tight to the data.
  if (plot.y_min) {
    L.y_ticks = niceTicks(*plot.y_min, *plot.y_max, true);
  } else {
    const double m = 0.04 * (yr.hi - yr.lo);
    L.y_ticks = niceTicks(yr.lo - m, yr.hi + m, false);
  }
  const bool x_fixed = plot.x_min.has_value();
  const double x_lo = x_fixed ? *plot.x_min : xr.lo, x_hi = x_fixed ? *plot.x_max : xr.hi;
  L.x_ticks = niceTicks(x_lo, x_hi, x_hi > x_lo);

  for (size_t i = 0; i < plot.series.size(); ++i)
    L.colours.push_back(plot.series[i].colour.value_or(paletteColour(i)));

  // Legend entries and their sizes.
  std::vector<size_t> named;
  if (plot.legend)
    for (size_t i = 0; i < plot.series.size(); ++i)
      if (!plot.series[i].name.empty()) named.push_back(i);
  const double row_h = fs * 1.45, sample_len = 2.2 * fs;
  std::vector<double> entry_w;
  double text_w = 0.0;
  for (size_t i : named) {
    entry_w.push_back(measure.textWidth(plot.series[i].name, fs, false));
    text_w = std::max(text_w, entry_w.back());
  }
  const double box_w = pad + sample_len + pad + text_w + pad * 1.5;
  const double box_h = static_cast<double>(named.size()) * row_h + pad;

  // Legend below the plot: entries in rows across the figure width.
  const double below_w = area.width - 2 * pad;
  std::vector<std::vector<size_t>> below_rows;
  auto belowItemWidth = [&](size_t r) { return sample_len + pad + entry_w[r] + 2.5 * pad; };
  for (size_t r = 0; r < named.size(); ++r) {
    if (below_rows.empty()) below_rows.emplace_back();
    double used = 0.0;
    for (size_t q : below_rows.back()) used += belowItemWidth(q);
    if (!below_rows.back().empty() && used + belowItemWidth(r) > below_w) below_rows.emplace_back();
    below_rows.back().push_back(r);
  }
  const double below_h = static_cast<double>(below_rows.size()) * row_h + pad;

  double y_label_w = 0.0;
  for (const std::string& s : L.y_ticks.labels)
    y_label_w = std::max(y_label_w, measure.textWidth(s, fs, false));
  L.tick_label_gap = 0.6 * pad + 2.0;

  // Frame and label positions, given the height reserved for a legend below.
  auto placeFrame = [&](double legend_below_h) {
    double top = area.top + pad;
    L.title_anchor.reset();
    if (style.draw_title && !plot.title.empty()) {
      L.title_anchor = Point2{area.left + area.width / 2, top + title_fs * kCapHeight};
      top += title_fs * 1.2 + pad;
    } else {
      top += fs * 0.6;  // room for the half of the top tick label above the frame
    }
    double bottom = area.bottom() - pad - legend_below_h;
    L.x_label_anchor.reset();
    if (!plot.x_label.empty()) {
      L.x_label_anchor = Point2{0, bottom - label_fs * 0.24};
      bottom -= label_fs * 1.2 + pad;
    }
    bottom -= fs * 1.2 + L.tick_label_gap;
    double left = area.left + pad;
    L.y_label_anchor.reset();
    if (!plot.y_label.empty()) {
      L.y_label_anchor = Point2{left + label_fs * 0.95, 0};
      left += label_fs * 1.2 + pad;
    }
    left += y_label_w + L.tick_label_gap;
    double right = area.right() - pad;
    if (!L.x_ticks.labels.empty())
      right -= std::max(0.0, measure.textWidth(L.x_ticks.labels.back(), fs, false) / 2 - pad);
    L.frame = DeviceRect{left, top, std::max(1.0, right - left), std::max(1.0, bottom - top)};
    if (L.x_label_anchor) L.x_label_anchor->x = L.frame.left + L.frame.width / 2;
    if (L.y_label_anchor) L.y_label_anchor->y = L.frame.top + L.frame.height / 2;
  };

  // Inside a frame corner when one is (nearly) free of data and limit lines; else below.
  long total_samples = 0;
  for (const Series& s : plot.series) total_samples += static_cast<long>(8 * s.x.size());
  bool below = named.size() > 6;
  DeviceRect box{0, 0, box_w, box_h};
  placeFrame(0.0);
  if (!named.empty() && !below) {
    if (box_w > 0.45 * L.frame.width || box_h > 0.5 * L.frame.height) below = true;
  }
  if (!named.empty() && !below) {
    const std::array<Point2, 4> corners = {
        Point2{L.frame.right() - pad - box_w, L.frame.top + pad},
        Point2{L.frame.left + pad, L.frame.top + pad},
        Point2{L.frame.right() - pad - box_w, L.frame.bottom() - pad - box_h},
        Point2{L.frame.left + pad, L.frame.bottom() - pad - box_h}};
    long best = std::numeric_limits<long>::max();
    for (const Point2& c : corners) {
      long count = 0;
      auto inside = [&](double px, double py) {
        return px >= c.x - pad && px <= c.x + box_w + pad && py >= c.y - pad &&
               py <= c.y + box_h + pad;
      };
      for (const Series& s : plot.series)
        for (size_t k = 0; k < s.x.size(); ++k) {
          const double px = L.toDeviceX(s.x[k]), py = L.toDeviceY(s.y[k]);
          count += inside(px, py);
          if (k + 1 < s.x.size())
            for (int j = 1; j < 8; ++j) {
              const double t = j / 8.0;
              count += inside(px + t * (L.toDeviceX(s.x[k + 1]) - px),
                              py + t * (L.toDeviceY(s.y[k + 1]) - py));
            }
        }
      for (const HLine& h : plot.hlines) {  // the line and its label above or below it
        const double py = L.toDeviceY(h.y);
        if (py >= c.y - fs * 1.6 && py <= c.y + box_h + fs * 1.6) count += 1000000;
      }
      if (count < best) {
        best = count;
        box.left = c.x;
        box.top = c.y;
      }
    }
    below = best > std::max<long>(2, total_samples / 200);
  }
  if (!named.empty() && below) placeFrame(below_h);

  // Thin out x ticks whose labels would collide.
  for (int max_ticks = 9; max_ticks >= 3; --max_ticks) {
    double widest = 0.0;
    for (const std::string& s : L.x_ticks.labels)
      widest = std::max(widest, measure.textWidth(s, fs, false));
    if (L.x_ticks.values.size() < 2) break;
    const double spacing =
        L.frame.width / static_cast<double>(L.x_ticks.values.size() - 1) *
        ((L.x_ticks.values.back() - L.x_ticks.values.front()) / (L.x_ticks.hi - L.x_ticks.lo));
    if (widest + 2 * pad < spacing) break;
    NiceTicksOptions o;
    o.min_ticks = 2;
    o.max_ticks = max_ticks;
    o.target_ticks = std::max(2, max_ticks - 2);
    L.x_ticks = niceTicks(x_lo, x_hi, x_hi > x_lo, o);
  }

  if (named.empty()) return L;
  auto entry = [&](size_t r, double x, double cy) {
    const size_t i = named[r];
    const Series& s = plot.series[i];
    LegendEntry e;
    e.text = s.name;
    e.stroke = Stroke{L.colours[i], style.line_width * s.line_width, s.dashed};
    e.sample_from = Point2{x, cy};
    e.sample_to = Point2{x + sample_len, cy};
    e.text_anchor = Point2{e.sample_to.x + pad, cy + fs * kCapHeight / 2};
    L.legend.push_back(e);
  };
  if (below) {
    double cy = area.bottom() - below_h + pad / 2 + row_h / 2;
    for (const std::vector<size_t>& row : below_rows) {
      double used = 0.0;
      for (size_t r : row) used += belowItemWidth(r);
      double x = area.left + (area.width - used) / 2 + 1.25 * pad;
      for (size_t r : row) {
        entry(r, x, cy);
        x += belowItemWidth(r);
      }
      cy += row_h;
    }
    return L;
  }
  L.legend_box = box;
  for (size_t r = 0; r < named.size(); ++r)
    entry(r, box.left + pad, box.top + pad / 2 + row_h * (static_cast<double>(r) + 0.5));
  return L;
}

void drawLinePlot(const LinePlot& plot, const LinePlotLayout& L, Canvas& canvas) {
  const PlotStyle& st = L.style;
  const double fs = st.font_size;
  const DeviceRect& f = L.frame;
  canvas.rect(f, Rgb{255, 255, 255}, std::nullopt);

  const Stroke grid{kGrid, 0.5 * st.line_width, false};
  for (double v : L.y_ticks.values) {
    const double y = L.toDeviceY(v);
    canvas.line({f.left, y}, {f.right(), y}, grid);
  }
  for (double v : L.x_ticks.values) {
    const double x = L.toDeviceX(v);
    canvas.line({x, f.top}, {x, f.bottom()}, grid);
  }

  canvas.pushClip(f);
  std::vector<Point2> pts;
  for (size_t i = 0; i < plot.series.size(); ++i) {
    const Series& s = plot.series[i];
    pts.clear();
    for (size_t k = 0; k < s.x.size(); ++k)
      pts.push_back({L.toDeviceX(s.x[k]), L.toDeviceY(s.y[k])});
    const Stroke stroke{L.colours[i], st.line_width * s.line_width, s.dashed};
    if (pts.size() == 1) {
      const double r = stroke.width * 1.5;
      canvas.rect({pts[0].x - r, pts[0].y - r, 2 * r, 2 * r}, stroke.colour, std::nullopt);
    } else {
      canvas.polyline(pts, stroke);
    }
  }
  for (const HLine& h : plot.hlines) {
    const double y = L.toDeviceY(h.y);
    canvas.line({f.left, y}, {f.right(), y}, Stroke{h.colour, st.line_width, h.dashed});
  }
  canvas.popClip();

  // Limit-line labels: above the line, or below it when it runs near the frame top.
  for (const HLine& h : plot.hlines) {
    const double y = L.toDeviceY(h.y);
    if (h.label.empty() || y < f.top - 0.5 || y > f.bottom() + 0.5) continue;
    const double lfs = 0.9 * fs;
    const bool above = y - f.top > lfs * 1.6;
    const double base = above ? y - 0.45 * lfs : y + lfs * (kCapHeight + 0.45);
    canvas.text({f.right() - st.pad, base}, h.label,
                TextStyle{lfs, h.colour, false, TextAlign::kRight, false});
  }

  canvas.rect(f, std::nullopt, Stroke{kFrame, 0.7 * st.line_width, false});
  const TextStyle tick_style{fs, kText, false, TextAlign::kRight, false};
  for (size_t k = 0; k < L.y_ticks.values.size(); ++k) {
    const double y = L.toDeviceY(L.y_ticks.values[k]);
    canvas.line({f.left - 2.0, y}, {f.left, y}, Stroke{kFrame, 0.7 * st.line_width, false});
    canvas.text({f.left - L.tick_label_gap, y + fs * kCapHeight / 2},
                typographicMinus(L.y_ticks.labels[k]), tick_style);
  }
  TextStyle xtick = tick_style;
  xtick.align = TextAlign::kCenter;
  for (size_t k = 0; k < L.x_ticks.values.size(); ++k) {
    const double x = L.toDeviceX(L.x_ticks.values[k]);
    canvas.line({x, f.bottom()}, {x, f.bottom() + 2.0}, Stroke{kFrame, 0.7 * st.line_width, false});
    canvas.text({x, f.bottom() + L.tick_label_gap + fs * kCapHeight},
                typographicMinus(L.x_ticks.labels[k]), xtick);
  }
  if (L.x_label_anchor)
    canvas.text(*L.x_label_anchor, plot.x_label,
                TextStyle{1.1 * fs, kText, false, TextAlign::kCenter, false});
  if (L.y_label_anchor)
    canvas.text(*L.y_label_anchor, plot.y_label,
                TextStyle{1.1 * fs, kText, false, TextAlign::kCenter, true});
  if (L.title_anchor)
    canvas.text(*L.title_anchor, plot.title,
                TextStyle{1.25 * fs, kText, true, TextAlign::kCenter, false});

  if (L.legend_box)
    canvas.rect(*L.legend_box, Rgb{255, 255, 255},
                Stroke{kLegendBorder, 0.5 * st.line_width, false});
  for (const LegendEntry& e : L.legend) {
    canvas.line(e.sample_from, e.sample_to, e.stroke);
    canvas.text(e.text_anchor, e.text, TextStyle{fs, kText, false, TextAlign::kLeft, false});
  }
}

}  // namespace skinbot::report
