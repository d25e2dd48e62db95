#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.h"
#include "report/plot/line_plot.h"
#include "report/plot/line_plot_png.h"

using namespace skinbot;
using namespace skinbot::report;

namespace {

LinePlot torquePlot() {
  LinePlot p;
  p.title = "Knee torque";
  p.x_label = "time (s)";
  p.y_label = "torque (N·m)";
  Series s;
  s.name = "front left knee";
  for (int i = 0; i <= 200; ++i) {
    s.x.push_back(i * 0.01);
    s.y.push_back(1.5 * std::sin(i * 0.05));
  }
  p.series.push_back(s);
  p.hlines.push_back({1.96, "+1.96 N·m limit", Rgb{200, 0, 0}, false});
  p.hlines.push_back({-1.96, "-1.96 N·m limit", Rgb{200, 0, 0}, false});
  return p;
}

template <class F>
std::string plotErrorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

/// Measures text as 0.5 em per byte (enough for layout properties).
class FixedMeasure final : public Canvas {
 public:
  void polyline(std::span<const Point2>, const Stroke&) override {}
  void rect(const DeviceRect&, std::optional<Rgb>, std::optional<Stroke>) override {}
  void text(Point2, std::string_view, const TextStyle&) override {}
  [[nodiscard]] double textWidth(std::string_view t, double size, bool) const override {
    return 0.5 * size * static_cast<double>(t.size());
  }
  void pushClip(const DeviceRect&) override {}
  void popClip() override {}
};

}  // namespace

TEST(PlotLinePlot, NaNInSeriesNamesTheSeries) {
  LinePlot p = torquePlot();
  p.series[0].y[17] = NAN;
  const std::string m = plotErrorOf([&] { validateLinePlot(p); });
  EXPECT_NE(m.find("front left knee"), std::string::npos) << m;
  EXPECT_NE(m.find("point 17"), std::string::npos) << m;
  EXPECT_THROW(renderLinePlotPng(p, 400, 300), Error);
}

TEST(PlotLinePlot, LengthMismatchAndBadRangesAreErrors) {
  LinePlot p = torquePlot();
  p.series[0].x.pop_back();
  const std::string m = plotErrorOf([&] { validateLinePlot(p); });
  EXPECT_NE(m.find("front left knee"), std::string::npos) << m;
  EXPECT_NE(m.find("201"), std::string::npos) << m;

  LinePlot q = torquePlot();
  q.y_min = 1.0;
  EXPECT_NE(plotErrorOf([&] { validateLinePlot(q); }).find("both min and max"), std::string::npos);
  q.y_max = 0.5;
  EXPECT_NE(plotErrorOf([&] { validateLinePlot(q); }).find("min < max"), std::string::npos);

  LinePlot e;
  e.title = "empty";
  EXPECT_NE(plotErrorOf([&] { validateLinePlot(e); }).find("'empty' has no series"), std::string::npos);
  LinePlot h = torquePlot();
  h.hlines[0].y = INFINITY;
  EXPECT_NE(plotErrorOf([&] { validateLinePlot(h); }).find("+1.96 N·m limit"), std::string::npos);
}

TEST(PlotLinePlot, LayoutMapsTheTickRangeOntoTheFrameAndIncludesLimitLines) {
  const LinePlot p = torquePlot();
  FixedMeasure m;
  const DeviceRect area{10, 20, 480, 260};
  const LinePlotLayout L = layoutLinePlot(p, area, m);
  EXPECT_NEAR(L.toDeviceX(L.x_ticks.lo), L.frame.left, 1e-9);
  EXPECT_NEAR(L.toDeviceX(L.x_ticks.hi), L.frame.right(), 1e-9);
  EXPECT_NEAR(L.toDeviceY(L.y_ticks.lo), L.frame.bottom(), 1e-9);
  EXPECT_NEAR(L.toDeviceY(L.y_ticks.hi), L.frame.top, 1e-9);
  // Limit lines lie inside the frame, data too.
  EXPECT_LE(L.y_ticks.lo, -1.96);
  EXPECT_GE(L.y_ticks.hi, 1.96);
  // Frame and legend inside the figure area.
  EXPECT_GE(L.frame.left, area.left);
  EXPECT_GE(L.frame.top, area.top);
  EXPECT_LE(L.frame.right(), area.right());
  EXPECT_LE(L.frame.bottom(), area.bottom());
  ASSERT_TRUE(L.legend_box.has_value());
  EXPECT_GE(L.legend_box->left, L.frame.left);
  EXPECT_LE(L.legend_box->right(), L.frame.right());
  // Default colour from the palette.
  EXPECT_EQ(L.colours[0], paletteColour(0));
}

TEST(PlotLinePlot, LegendAvoidsTheData) {
  // A zigzag fills the top of the frame and a short floor segment its bottom-left corner:
  // the legend must go to the bottom-right corner.
  LinePlot p;
  Series s;
  s.name = "ramp";
  for (int i = 0; i <= 50; ++i) {
    s.x.push_back(i / 50.0);
    s.y.push_back(i % 2 ? 1.0 : 0.6);
  }
  Series lo;
  lo.name = "floor";
  lo.x = {0.0, 0.3};
  lo.y = {0.0, 0.0};
  p.series = {s, lo};
  p.y_min = -0.1;  // fixed, so the zigzag reaches the frame top
  p.y_max = 1.0;
  FixedMeasure m;
  const LinePlotLayout L = layoutLinePlot(p, DeviceRect{0, 0, 500, 300}, m);
  ASSERT_TRUE(L.legend_box.has_value());
  EXPECT_GT(L.legend_box->top, L.toDeviceY(0.6)) << "legend placed over the zigzag";
  EXPECT_GT(L.legend_box->left, L.toDeviceX(0.3)) << "legend placed over the floor segment";
}

TEST(PlotLinePlot, LegendGoesBelowWhenEveryCornerIsTaken) {
  // Limit lines near the top and the bottom cross every corner: the legend must not hide
  // them or their labels.
  LinePlot p = torquePlot();
  Series s2 = p.series[0];
  s2.name = "hind left knee";
  p.series.push_back(s2);
  FixedMeasure m;
  const LinePlotLayout L = layoutLinePlot(p, DeviceRect{0, 0, 400, 200}, m);
  EXPECT_FALSE(L.legend_box.has_value());
  ASSERT_EQ(L.legend.size(), 2u);
  for (const LegendEntry& e : L.legend) {
    EXPECT_GT(e.sample_from.y, L.frame.bottom());
    EXPECT_LT(e.sample_from.y, 200.0);
    EXPECT_GT(e.sample_from.y, L.x_label_anchor->y) << "legend overlaps the x label";
  }
}

TEST(PlotLinePlot, PngLimitLineIsDrawnWhereTheMappingPutsIt) {
  LinePlot p = torquePlot();
  p.y_min = -2.0;
  p.y_max = 2.0;
  p.legend = false;
  LinePlotLayout L;
  const Image img = renderLinePlotPng(p, 800, 480, &L);
  ASSERT_EQ(img.width, 800);
  ASSERT_EQ(img.height, 480);
  // Independent check of the mapping on a fixed range: 1.96 sits 0.04/4 of the height
  // below the frame top.
  const double expect_row = L.frame.top + (2.0 - 1.96) / 4.0 * L.frame.height;
  EXPECT_NEAR(L.toDeviceY(1.96), expect_row, 1e-9);
  const double mid_row = L.toDeviceY(0.0);
  EXPECT_NEAR(mid_row, L.frame.top + L.frame.height / 2, 1e-9);

  // Sample columns right of the middle (away from the labels near the right end and the
  // curve where it is far from the limit).
  auto redAt = [&](int x, int y) {
    const std::uint8_t* px = img.at(x, y);
    return px[0] > 150 && px[1] < 90 && px[2] < 90;
  };
  for (double y : {1.96, -1.96}) {
    const int row = static_cast<int>(std::lround(L.toDeviceY(y)));
    int hits = 0, n = 0;
    for (int x = static_cast<int>(L.frame.left) + 5;
         x < static_cast<int>(L.frame.left + 0.6 * L.frame.width); x += 7, ++n)
      hits += redAt(x, row);
    EXPECT_GT(hits, n * 9 / 10) << "limit line " << y << " not at row " << row;
    // Two rows away there is no red line.
    int off = 0;
    for (int x = static_cast<int>(L.frame.left) + 5;
         x < static_cast<int>(L.frame.left + 0.6 * L.frame.width); x += 7)
      off += redAt(x, row + (y > 0 ? 3 : -3));
    EXPECT_LT(off, n / 10);
  }
  // The series (Okabe-Ito blue) appears somewhere, and the background is white.
  bool blue = false;
  for (int y = 0; y < img.height && !blue; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* px = img.at(x, y);
      if (px[0] < 30 && px[1] > 90 && px[1] < 140 && px[2] > 150) {
        blue = true;
        break;
      }
    }
  EXPECT_TRUE(blue);
  const std::uint8_t* corner = img.at(1, 1);
  EXPECT_EQ(corner[0] + corner[1] + corner[2], 3 * 255);
}

TEST(PlotLinePlot, PngRejectsTinySizes) {
  EXPECT_THROW(renderLinePlotPng(torquePlot(), 10, 10), Error);
}
