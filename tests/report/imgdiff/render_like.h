#pragma once
/// A synthetic, render-like test image drawn with OpenCV: a light background gradient, a
/// ground plane with an anti-aliased grid, a shaded ellipsoid body with anti-aliased edges, legs
/// (thick anti-aliased lines), joints, a colour bar and anti-aliased text. Everything scales with
/// the image size, so the same scene can be drawn at 160 x 120 and at 1280 x 720.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "report/image.h"

namespace skinbot::test {

inline report::Image imageFromRgbMat(const cv::Mat& rgb) {
  report::Image img(rgb.cols, rgb.rows);
  for (int y = 0; y < rgb.rows; ++y)
    std::memcpy(img.at(0, y), rgb.ptr<uchar>(y), static_cast<size_t>(rgb.cols) * 3);
  return img;
}

inline cv::Mat rgbMatFromImage(const report::Image& img) {
  cv::Mat m(img.height, img.width, CV_8UC3);
  for (int y = 0; y < img.height; ++y)
    std::memcpy(m.ptr<uchar>(y), img.at(0, y), static_cast<size_t>(img.width) * 3);
  return m;
}

/// The scene at width x height (RGB channel order). `shift_px` moves the robot (body, legs,
/// joints) to the right by that many pixels (sub-pixel allowed: drawn with 1/16 px precision),
/// leaving background, ground grid, colour bar and text in place; `text_shift_px` moves the
/// title by whole pixels.
inline cv::Mat renderLikeScene(int width, int height, double shift_px = 0.0,
                               int text_shift_px = 0) {
  constexpr int kShift = 4, kOne = 1 << kShift;  // cv drawing with 1/16 px coordinates
  const double s = std::min(width / 160.0, height / 120.0);
  const auto P = [&](double fx, double fy, double dx = 0.0) {
    return cv::Point(static_cast<int>(std::lround((fx * width + dx) * kOne)),
                     static_cast<int>(std::lround((fy * height) * kOne)));
  };
  cv::Mat m(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double t = double(y) / height;
      m.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(247 - 20 * t),
                                        static_cast<uchar>(248 - 14 * t), static_cast<uchar>(250));
    }
  // Ground plane (a trapezoid) with grid lines.
  const std::vector<cv::Point> ground = {P(0.05, 0.62), P(0.85, 0.62), P(0.98, 0.95), P(0.0, 0.95)};
  cv::fillConvexPoly(m, ground, cv::Scalar(214, 218, 222), cv::LINE_AA, kShift);
  for (int i = 0; i <= 8; ++i) {
    const double f = i / 8.0;
    cv::line(m, P(0.05 + 0.8 * f, 0.62), P(0.98 * f, 0.95), cv::Scalar(170, 176, 184), 1,
             cv::LINE_AA, kShift);
  }
  for (int i = 0; i <= 4; ++i) {
    const double f = i / 4.0, y = 0.62 + 0.33 * f;
    cv::line(m, P(0.05 - 0.05 * f, y), P(0.85 + 0.13 * f, y), cv::Scalar(170, 176, 184), 1,
             cv::LINE_AA, kShift);
  }
  // Legs: thick anti-aliased lines from the body to the ground, joints as discs.
  const int leg_w = std::max(1, static_cast<int>(std::lround(3 * s)));
  for (const double fx : {0.28, 0.40, 0.58, 0.70}) {
    const cv::Point hip = P(fx, 0.50, shift_px), knee = P(fx - 0.04, 0.66, shift_px),
                    foot = P(fx - 0.01, 0.80, shift_px);
    cv::line(m, hip, knee, cv::Scalar(90, 96, 110), leg_w, cv::LINE_AA, kShift);
    cv::line(m, knee, foot, cv::Scalar(90, 96, 110), leg_w, cv::LINE_AA, kShift);
    cv::circle(m, knee, static_cast<int>(std::lround(2.5 * s * kOne)), cv::Scalar(60, 64, 72),
               cv::FILLED, cv::LINE_AA, kShift);
  }
  // Shaded body: a Lambert-shaded ellipsoid blended in through an anti-aliased coverage mask.
  const double cx = 0.49 * width + shift_px, cy = 0.42 * height, ax = 0.27 * width,
               ay = 0.15 * height;
  cv::Mat cover(height, width, CV_8UC1, cv::Scalar(0));
  cv::ellipse(
      cover, P(0.49, 0.42, shift_px),
      cv::Size(static_cast<int>(std::lround(ax * kOne)), static_cast<int>(std::lround(ay * kOne))),
      0, 0, 360, cv::Scalar(255), cv::FILLED, cv::LINE_AA, kShift);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const int c = cover.at<uchar>(y, x);
      if (c == 0) continue;
      const double u = std::clamp((x + 0.5 - cx) / ax, -1.0, 1.0),
                   v = std::clamp((y + 0.5 - cy) / ay, -1.0, 1.0);
      const double nz = std::sqrt(std::max(0.0, 1.0 - u * u - v * v));
      const double lambert = std::clamp(0.35 + 0.65 * (-0.4 * u - 0.5 * v + 0.77 * nz), 0.0, 1.0);
      const double a = c / 255.0;
      cv::Vec3b& p = m.at<cv::Vec3b>(y, x);
      const double body[3] = {235 * lambert, 120 * lambert + 20, 60 * lambert + 15};
      for (int k = 0; k < 3; ++k)
        p[k] = static_cast<uchar>(std::lround((1 - a) * p[k] + a * body[k]));
    }
  // Colour bar: a vertical dark-purple-to-yellow gradient in a frame, with tick labels.
  const int bx0 = static_cast<int>(0.92 * width), bx1 = static_cast<int>(0.95 * width);
  const int by0 = static_cast<int>(0.15 * height), by1 = static_cast<int>(0.85 * height);
  cv::rectangle(m, {bx0 - 1, by0 - 1}, {bx1, by1}, cv::Scalar(77, 79, 84), 1);
  for (int y = by0; y < by1; ++y) {
    const double t = double(by1 - 1 - y) / std::max(1, by1 - by0 - 1);
    cv::line(m, {bx0, y}, {bx1 - 1, y},
             cv::Scalar(20 + 230 * t, 10 + 220 * std::pow(t, 1.5), 80 + 60 * std::sin(3 * t)), 1);
  }
  const double font = 0.3 * s;
  const int thick = std::max(1, static_cast<int>(std::lround(0.5 * s)));
  for (int i = 0; i <= 4; ++i) {
    const int y = by1 - (by1 - by0) * i / 4;
    const std::string label = std::to_string(i * 25);
    int base = 0;
    const cv::Size sz = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, font, thick, &base);
    cv::putText(m, label, {bx0 - sz.width - static_cast<int>(3 * s), y + sz.height / 2},
                cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(30, 30, 30), thick, cv::LINE_AA);
  }
  cv::putText(m, "Beetle: skin stress, t = 1.25 s",
              {static_cast<int>(std::lround(4 * s)) + text_shift_px, static_cast<int>(10 * s)},
              cv::FONT_HERSHEY_SIMPLEX, 0.32 * s, cv::Scalar(25, 25, 30), thick, cv::LINE_AA);
  return m;
}

/// JPEG encode + decode of an RGB image at `quality` (OpenCV's default 4:2:0 chroma).
inline report::Image jpegRoundTrip(const report::Image& img, int quality) {
  std::vector<uchar> bytes;
  cv::Mat bgr;
  cv::cvtColor(rgbMatFromImage(img), bgr, cv::COLOR_RGB2BGR);
  cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, quality});
  cv::Mat rgb;
  cv::cvtColor(cv::imdecode(bytes, cv::IMREAD_COLOR), rgb, cv::COLOR_BGR2RGB);
  return imageFromRgbMat(rgb);
}

}  // namespace skinbot::test
