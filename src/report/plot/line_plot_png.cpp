#include "report/plot/line_plot_png.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "core/error.h"

namespace skinbot::report {
namespace {

constexpr int kShift = 4;  // fixed-point bits for sub-pixel anti-aliased drawing
constexpr double kOne = 1 << kShift;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

/// Replaces what Hershey fonts cannot draw by ASCII look-alikes (see the header).
std::string toHersheyAscii(std::string_view s) {
  std::string out;
  for (size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      out += static_cast<char>(c);
      ++i;
      continue;
    }
    size_t len = (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 1;
    len = std::min(len, s.size() - i);
    const std::string_view cp = s.substr(i, len);
    if (cp == "\u00B7" || cp == "\u22C5")
      out += '.';
    else if (cp == "\u00B1")
      out += "+/-";
    else if (cp == "\u00B0")
      out += " deg";
    else if (cp == "\u00B2")
      out += "^2";
    else if (cp == "\u00B3")
      out += "^3";
    else if (cp == "\u00B5" || cp == "\u03BC")
      out += 'u';
    else if (cp == "\u2212" || cp == "\u2013" || cp == "\u2014")
      out += '-';
    else if (cp == "\u00D7")
      out += 'x';
    else
      out += '?';
    i += len;
  }
  return out;
}

/// Hershey stroke thickness in pixels for a font size (pixels).
int strokeFor(double size, bool bold) {
  const int regular = size < 30 ? 1 : 2;
  return bold ? regular + 1 : regular;
}

class OpenCvCanvas final : public Canvas {
 public:
  explicit OpenCvCanvas(cv::Mat& img) : img_(img), clip_(0, 0, img.cols, img.rows) {
    int base = 0;
    cap_at_scale1_ = cv::getTextSize("H", kFont, 1.0, 1, &base).height;
  }

  void polyline(std::span<const Point2> pts, const Stroke& s) override {
    if (pts.size() < 2) return;
    if (!s.dashed) {
      drawSolid(pts, s);
      return;
    }
    // Split into dashes, carrying the pattern phase across vertices.
    const double on = std::max(3.0, 4.0 * s.width), off = std::max(2.0, 2.5 * s.width);
    double phase = 0.0;  // distance into the current on+off period
    std::vector<Point2> dash;
    for (size_t i = 0; i + 1 < pts.size(); ++i) {
      const Point2 a = pts[i], b = pts[i + 1];
      const double len = std::hypot(b.x - a.x, b.y - a.y);
      double t = 0.0;
      while (t < len) {
        const bool drawing = phase < on;
        const double left = drawing ? on - phase : on + off - phase;
        const double step = std::min(left, len - t);
        const Point2 p0{a.x + (b.x - a.x) * t / len, a.y + (b.y - a.y) * t / len};
        const Point2 p1{a.x + (b.x - a.x) * (t + step) / len, a.y + (b.y - a.y) * (t + step) / len};
        if (drawing) {
          if (dash.empty()) dash.push_back(p0);
          dash.push_back(p1);
        }
        t += step;
        phase += step;
        if (phase >= on && !dash.empty()) {
          drawSolid(dash, s);
          dash.clear();
        }
        if (phase >= on + off) phase = 0.0;
      }
    }
    if (dash.size() >= 2) drawSolid(dash, s);
  }

  void rect(const DeviceRect& r, std::optional<Rgb> fill, std::optional<Stroke> stroke) override {
    if (fill) {
      const cv::Rect px(
          static_cast<int>(std::lround(r.left)), static_cast<int>(std::lround(r.top)),
          static_cast<int>(std::lround(r.right())) - static_cast<int>(std::lround(r.left)),
          static_cast<int>(std::lround(r.bottom())) - static_cast<int>(std::lround(r.top)));
      const cv::Rect c = px & clip_;
      if (c.area() > 0) img_(c).setTo(cv::Scalar(fill->r, fill->g, fill->b));
    }
    if (stroke) {
      const Point2 p[5] = {{r.left, r.top},
                           {r.right(), r.top},
                           {r.right(), r.bottom()},
                           {r.left, r.bottom()},
                           {r.left, r.top}};
      drawSolid(p, *stroke);
    }
  }

  void text(Point2 anchor, std::string_view utf8, const TextStyle& st) override {
    const std::string s = toHersheyAscii(utf8);
    if (s.empty()) return;
    const double scale = st.size * kCapHeight / cap_at_scale1_;
    const int thick = strokeFor(st.size, st.bold);
    int base = 0;
    const cv::Size ts = cv::getTextSize(s, kFont, scale, thick, &base);
    const int margin = thick + 2;
    const int W = ts.width + 2 * margin, H = ts.height + base + 2 * margin;
    const int bl = margin + ts.height;  // baseline row inside the mask
    cv::Mat mask(H, W, CV_8U, cv::Scalar(0));
    cv::putText(mask, s, {margin, bl}, kFont, scale, cv::Scalar(255), thick, cv::LINE_AA);
    const double shift = st.align == TextAlign::kLeft     ? 0.0
                         : st.align == TextAlign::kCenter ? ts.width / 2.0
                                                          : static_cast<double>(ts.width);
    int ox, oy;
    if (st.vertical) {
      cv::Mat rot;
      cv::rotate(mask, rot, cv::ROTATE_90_COUNTERCLOCKWISE);
      mask = rot;  // mask (u, v) -> rotated (v, W-1-u)
      ox = static_cast<int>(std::lround(anchor.x)) - bl;
      oy = static_cast<int>(std::lround(anchor.y + shift)) - (W - 1 - margin);
    } else {
      ox = static_cast<int>(std::lround(anchor.x - shift)) - margin;
      oy = static_cast<int>(std::lround(anchor.y)) - bl;
    }
    blend(mask, ox, oy, st.colour);
  }

  [[nodiscard]] double textWidth(std::string_view utf8, double size, bool bold) const override {
    const std::string s = toHersheyAscii(utf8);
    const double scale = size * kCapHeight / cap_at_scale1_;
    int base = 0;
    const int thick = strokeFor(size, bold);
    return cv::getTextSize(s, kFont, scale, thick, &base).width;
  }

  void pushClip(const DeviceRect& r) override {
    const int x0 = static_cast<int>(std::floor(r.left)), y0 = static_cast<int>(std::floor(r.top));
    const int x1 = static_cast<int>(std::ceil(r.right())) + 1,
              y1 = static_cast<int>(std::ceil(r.bottom())) + 1;
    clip_ = cv::Rect(x0, y0, x1 - x0, y1 - y0) & cv::Rect(0, 0, img_.cols, img_.rows);
  }
  void popClip() override { clip_ = cv::Rect(0, 0, img_.cols, img_.rows); }

 private:
  void drawSolid(std::span<const Point2> pts, const Stroke& s) {
    if (clip_.area() <= 0) return;
    cv::Mat roi = img_(clip_);
    std::vector<cv::Point> ip;
    ip.reserve(pts.size());
    for (const Point2& p : pts)
      ip.emplace_back(static_cast<int>(std::lround((p.x - clip_.x) * kOne)),
                      static_cast<int>(std::lround((p.y - clip_.y) * kOne)));
    const int thick = std::max(1, static_cast<int>(std::lround(s.width)));
    const std::vector<std::vector<cv::Point>> polys{ip};
    cv::polylines(roi, polys, false, cv::Scalar(s.colour.r, s.colour.g, s.colour.b), thick,
                  cv::LINE_AA, kShift);
  }

  void blend(const cv::Mat& mask, int ox, int oy, Rgb c) {
    const cv::Rect dst = cv::Rect(ox, oy, mask.cols, mask.rows) & clip_;
    for (int y = dst.y; y < dst.y + dst.height; ++y) {
      const std::uint8_t* m = mask.ptr<std::uint8_t>(y - oy);
      std::uint8_t* p = img_.ptr<std::uint8_t>(y);
      for (int x = dst.x; x < dst.x + dst.width; ++x) {
        const int a = m[x - ox];
        if (a == 0) continue;
        std::uint8_t* px = p + 3 * x;
        px[0] = static_cast<std::uint8_t>((px[0] * (255 - a) + c.r * a + 127) / 255);
        px[1] = static_cast<std::uint8_t>((px[1] * (255 - a) + c.g * a + 127) / 255);
        px[2] = static_cast<std::uint8_t>((px[2] * (255 - a) + c.b * a + 127) / 255);
      }
    }
  }

  cv::Mat& img_;
  cv::Rect clip_;
  int cap_at_scale1_ = 22;
};

}  // namespace

Image renderLinePlotPng(const LinePlot& plot, int width, int height, LinePlotLayout* layout_out) {
  if (width < 64 || height < 48)
    throwBadInput("renderLinePlotPng: image size " + std::to_string(width) + "x" +
                  std::to_string(height) + " is below the minimum 64x48");
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  OpenCvCanvas canvas(img);
  PlotStyle style;
  const double unit = std::min(width / 1.6, static_cast<double>(height));
  style.font_size = std::clamp(unit / 28.0, 10.0, 40.0);
  style.line_width = std::max(1.5, unit / 260.0);
  style.pad = style.font_size * 0.5;
  const LinePlotLayout layout = layoutLinePlot(
      plot, DeviceRect{0, 0, static_cast<double>(width), static_cast<double>(height)}, canvas,
      style);
  drawLinePlot(plot, layout, canvas);
  if (layout_out) *layout_out = layout;
  Image out(width, height);
  for (int y = 0; y < height; ++y)
    std::memcpy(out.at(0, y), img.ptr<std::uint8_t>(y), static_cast<size_t>(width) * 3);
  return out;
}

}  // namespace skinbot::report
