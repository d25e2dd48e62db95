#include "report/render/overlay_text.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace skinbot::report::render {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// Font scale and stroke thickness for a cap height in pixels (Hershey simplex capitals are
// about 21.4 px high at scale 1, measured with cv::getTextSize on "H").
double fontScale(double height_px) { return height_px / 21.4; }
int thickness(double height_px) {
  return std::max(1, static_cast<int>(std::lround(height_px / 11)));
}

cv::Scalar rgb(const Vec3& c) {
  const auto v = [](double x) { return std::clamp(x, 0.0, 1.0) * 255.0; };
  return cv::Scalar(v(c.x()), v(c.y()), v(c.z()));
}

}  // namespace

std::string asciiText(std::string_view text) {
  static const std::pair<std::string_view, std::string_view> kMap[] = {
      {"µ", "u"},  {"μ", "u"},  {"·", "*"},  {"°", " deg"}, {"×", "x"},  {"−", "-"},  {"–", "-"},
      {"—", "-"},  {"⁻", "^-"}, {"⁰", "^0"}, {"¹", "^1"},   {"²", "^2"}, {"³", "^3"}, {"⁴", "^4"},
      {"⁵", "^5"}, {"⁶", "^6"}, {"⁷", "^7"}, {"⁸", "^8"},   {"⁹", "^9"}, {"±", "+-"}};
  std::string out;
  bool in_superscript = false;
  for (size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      out += static_cast<char>(c);
      in_superscript = false;
      ++i;
      continue;
    }
    bool found = false;
    for (const auto& [from, to] : kMap) {
      if (text.substr(i, from.size()) != from) continue;
      // A run of superscripts takes one '^': "⁻⁵" -> "^-5".
      const bool sup = to.size() == 2 && to[0] == '^';
      out += sup && in_superscript ? to.substr(1) : to;
      in_superscript = sup;
      i += from.size();
      found = true;
      break;
    }
    if (found) continue;
    size_t n = 1;  // skip the whole UTF-8 sequence
    while (i + n < text.size() && (static_cast<unsigned char>(text[i + n]) & 0xC0) == 0x80) ++n;
    out += '?';
    in_superscript = false;
    i += n;
  }
  return out;
}

TextExtent measureText(std::string_view text, const TextStyle& style) {
  if (!(style.height_px > 0))
    throwBadInput("TextStyle.height_px must be > 0, got " + std::to_string(style.height_px));
  int baseline = 0;
  const cv::Size s = cv::getTextSize(asciiText(text), kFont, fontScale(style.height_px),
                                     thickness(style.height_px), &baseline);
  return {s.width, s.height};
}

void drawText(Image* image, std::string_view text, int x, int y, const TextStyle& style) {
  if (image == nullptr || image->empty() ||
      image->rgb.size() != static_cast<size_t>(image->width) * image->height * 3)
    throwBadInput("drawText: the image is empty or its buffer does not match its size");
  const TextExtent e = measureText(text, style);
  const int left = style.align == TextAlign::kRight ? x - e.width : x;
  cv::Mat m(image->height, image->width, CV_8UC3, image->rgb.data());  // RGB, shares pixels
  if (style.backing_opacity > 0) {
    const int pad = std::max(1, static_cast<int>(std::lround(style.height_px / 4)));
    const cv::Rect box =
        cv::Rect(left - pad, y - e.height - pad, e.width + 2 * pad, e.height + 2 * pad + pad) &
        cv::Rect(0, 0, image->width, image->height);
    if (box.area() > 0) {
      cv::Mat roi = m(box);
      cv::Mat fill(roi.size(), roi.type(), rgb(style.backing_color));
      const double a = std::clamp(style.backing_opacity, 0.0, 1.0);
      cv::addWeighted(fill, a, roi, 1.0 - a, 0.0, roi);
    }
  }
  cv::putText(m, asciiText(text), {left, y}, kFont, fontScale(style.height_px), rgb(style.color),
              thickness(style.height_px), cv::LINE_AA);
}

}  // namespace skinbot::report::render
