#include "scenes/cross_section_image.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "core/error.h"
#include "report/render/colormap.h"

namespace skinbot::scenes {

namespace render = report::render;
using report::Image;

namespace {

cv::Scalar bgr(const Vec3& rgb01) {
  auto c = [](double v) { return std::clamp(std::lround(255.0 * v), 0L, 255L); };
  return {static_cast<double>(c(rgb01.z())), static_cast<double>(c(rgb01.y())),
          static_cast<double>(c(rgb01.x()))};
}

/// A "nice" length (1, 2 or 5 x 10^k) not above `x`.
double niceBelow(double x) {
  const double e = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * e <= x) return m * e;
  return e;
}

}  // namespace

Image drawCrossSection(const design::CrossSection& cut, const CrossSectionImageOptions& o) {
  if (o.width <= 64 || o.height <= 64) throwBadInput("cross-section image: size must be > 64 px");
  if (!(o.thickness_min_m < o.thickness_max_m))
    throwBadInput("cross-section image: thickness range must have min < max");
  if (cut.polygons.empty()) throwBadInput("cross-section image: the cut is empty");

  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& p : cut.polygons)
    for (const Vec2& q : p.points) {
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
  const int margin = 40, bar_w = 150;
  const double plot_w = o.width - 2 * margin - bar_w, plot_h = o.height - 2 * margin - 30;
  const Vec2 span = (hi - lo).cwiseMax(Vec2::Constant(1e-6));
  const double s = std::min(plot_w / span.x(), plot_h / span.y());  // px per metre
  const Vec2 c = 0.5 * (lo + hi);
  const double cx = margin + 0.5 * plot_w, cy = margin + 30 + 0.5 * plot_h;
  // Fixed-point (4 fractional bits) coordinates so that edges are anti-aliased consistently.
  constexpr int kShift = 4;
  auto px = [&](const Vec2& q) {
    return cv::Point(static_cast<int>(std::lround((cx + s * (q.x() - c.x())) * (1 << kShift))),
                     static_cast<int>(std::lround((cy - s * (q.y() - c.y())) * (1 << kShift))));
  };

  cv::Mat img(o.height, o.width, CV_8UC3, cv::Scalar(255, 255, 255));
  for (const auto& p : cut.polygons) {
    std::vector<cv::Point> pts;
    for (const Vec2& q : p.points) pts.push_back(px(q));
    const double t = (p.thickness_m - o.thickness_min_m) / (o.thickness_max_m - o.thickness_min_m);
    const cv::Scalar col =
        bgr(render::colorMapRgb(render::ColorMap::kViridis, std::clamp(t, 0.0, 1.0)));
    cv::fillConvexPoly(img, pts, col, cv::LINE_AA, kShift);
  }
  for (const auto& seg : cut.outer_segments)
    cv::line(img, px(seg[0]), px(seg[1]), cv::Scalar(40, 40, 40), 2, cv::LINE_AA, kShift);
  for (const auto& seg : cut.inner_segments)
    cv::line(img, px(seg[0]), px(seg[1]), cv::Scalar(60, 60, 200), 2, cv::LINE_AA, kShift);

  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  if (!o.title.empty())
    cv::putText(img, o.title, {margin, margin}, font, 0.7, cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
  // Scale bar: a nice length of about a fifth of the plot width.
  const double bar_m = niceBelow(0.2 * plot_w / s);
  const int bx = margin, by = o.height - margin;
  cv::line(img, {bx, by}, {bx + static_cast<int>(std::lround(bar_m * s)), by}, cv::Scalar(0, 0, 0),
           3);
  char label[64];
  std::snprintf(label, sizeof label, "%g mm", bar_m * 1e3);
  cv::putText(img, label, {bx, by - 10}, font, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  // Colour bar of the thickness.
  const int x0 = o.width - margin - 40, y0 = margin + 40, y1 = o.height - margin - 20;
  for (int y = y0; y <= y1; ++y) {
    const double t = 1.0 - static_cast<double>(y - y0) / (y1 - y0);
    cv::line(img, {x0, y}, {x0 + 24, y}, bgr(render::colorMapRgb(render::ColorMap::kViridis, t)));
  }
  cv::rectangle(img, {x0, y0}, {x0 + 24, y1}, cv::Scalar(0, 0, 0), 1);
  for (int k = 0; k <= 4; ++k) {
    const double v = o.thickness_min_m + (o.thickness_max_m - o.thickness_min_m) * k / 4.0;
    const int y = y1 - (y1 - y0) * k / 4;
    std::snprintf(label, sizeof label, "%g", v * 1e3);
    cv::putText(img, label, {x0 - 52, y + 5}, font, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  cv::putText(img, "thickness (mm)", {x0 - 110, y0 - 14}, font, 0.55, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);

  Image out(o.width, o.height);
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x) {
      const cv::Vec3b v = img.at<cv::Vec3b>(y, x);
      std::uint8_t* d = out.at(x, y);
      d[0] = v[2];
      d[1] = v[1];
      d[2] = v[0];
    }
  return out;
}

}  // namespace skinbot::scenes
