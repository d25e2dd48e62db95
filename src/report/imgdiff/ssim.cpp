#include "report/imgdiff/ssim.h"

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "core/error.h"

namespace skinbot::report {
namespace {

void checkSameSize(const Image& a, const Image& b, const char* what) {
  if (a.empty() || b.empty())
    throwBadInput(std::string(what) + ": empty image (" + std::to_string(a.width) + "x" +
                  std::to_string(a.height) + " vs " + std::to_string(b.width) + "x" +
                  std::to_string(b.height) + ")");
  if (a.width != b.width || a.height != b.height)
    throwBadInput(std::string(what) + ": image sizes differ (" + std::to_string(a.width) + "x" +
                  std::to_string(a.height) + " vs " + std::to_string(b.width) + "x" +
                  std::to_string(b.height) + ")");
}

cv::Mat lumaOf(const Image& image) {
  cv::Mat y(image.height, image.width, CV_64F);
  for (int r = 0; r < image.height; ++r) {
    double* row = y.ptr<double>(r);
    for (int c = 0; c < image.width; ++c) {
      const std::uint8_t* p = image.at(c, r);
      row[c] = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
    }
  }
  return y;
}

cv::Mat gaussian(const cv::Mat& m) {
  cv::Mat out;
  cv::GaussianBlur(m, out, cv::Size(11, 11), 1.5, 1.5, cv::BORDER_REFLECT_101);
  return out;
}

}  // namespace

double meanSsimLuma(const Image& a, const Image& b) {
  checkSameSize(a, b, "meanSsimLuma");
  constexpr double kC1 = (0.01 * 255) * (0.01 * 255);
  constexpr double kC2 = (0.03 * 255) * (0.03 * 255);
  const cv::Mat x = lumaOf(a), y = lumaOf(b);
  const cv::Mat mu_x = gaussian(x), mu_y = gaussian(y);
  const cv::Mat mu_xx = mu_x.mul(mu_x), mu_yy = mu_y.mul(mu_y), mu_xy = mu_x.mul(mu_y);
  const cv::Mat var_x = gaussian(x.mul(x)) - mu_xx;
  const cv::Mat var_y = gaussian(y.mul(y)) - mu_yy;
  const cv::Mat cov_xy = gaussian(x.mul(y)) - mu_xy;
  const cv::Mat num = (2 * mu_xy + kC1).mul(2 * cov_xy + kC2);
  const cv::Mat den = (mu_xx + mu_yy + kC1).mul(var_x + var_y + kC2);
  cv::Mat ssim_map;
  cv::divide(num, den, ssim_map);
  return cv::mean(ssim_map)[0];
}

double psnrDb(const Image& a, const Image& b) {
  checkSameSize(a, b, "psnrDb");
  double sum_sq = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) {
    const double d = double(a.rgb[i]) - b.rgb[i];
    sum_sq += d * d;
  }
  if (sum_sq == 0) return std::numeric_limits<double>::infinity();
  const double mse = sum_sq / double(a.rgb.size());
  return 10.0 * std::log10(255.0 * 255.0 / mse);
}

}  // namespace skinbot::report
