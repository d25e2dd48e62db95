#include "report/video/compose.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "core/error.h"

namespace skinbot::report::video {
namespace {

Image filled(int width, int height, Rgb8 c) {
  Image img(width, height, 0);
  for (size_t i = 0; i < img.rgb.size(); i += 3) {
    img.rgb[i] = c.r;
    img.rgb[i + 1] = c.g;
    img.rgb[i + 2] = c.b;
  }
  return img;
}

void blit(const Image& src, int x0, int y0, Image* dst) {
  for (int y = 0; y < src.height; ++y)
    std::memcpy(dst->at(x0, y0 + y), src.at(0, y), static_cast<size_t>(src.width) * 3);
}

void requireImage(const Image& img, const std::string& what) {
  if (img.empty() || img.rgb.size() != static_cast<size_t>(img.width) * img.height * 3)
    throwBadInput(what + " is empty or its pixel buffer does not match " +
                  std::to_string(img.width) + "x" + std::to_string(img.height));
}

}  // namespace

Image composeSideBySide(const Image& a, const Image& b, int gap_px, Rgb8 gap_color) {
  requireImage(a, "composeSideBySide: left image");
  requireImage(b, "composeSideBySide: right image");
  if (gap_px < 0)
    throwBadInput("composeSideBySide: gap_px must be >= 0, got " + std::to_string(gap_px));
  const int h = std::max(a.height, b.height);
  Image out = filled(a.width + gap_px + b.width, h, gap_color);
  blit(a, 0, (h - a.height) / 2, &out);
  blit(b, a.width + gap_px, (h - b.height) / 2, &out);
  return out;
}

Image composeGrid(const std::vector<Image>& images, int columns, int gap_px, Rgb8 gap_color) {
  if (images.empty()) throwBadInput("composeGrid: no images given");
  if (columns < 1)
    throwBadInput("composeGrid: columns must be >= 1, got " + std::to_string(columns));
  if (gap_px < 0) throwBadInput("composeGrid: gap_px must be >= 0, got " + std::to_string(gap_px));
  int cell_w = 0, cell_h = 0;
  for (size_t i = 0; i < images.size(); ++i) {
    requireImage(images[i], "composeGrid: image " + std::to_string(i));
    cell_w = std::max(cell_w, images[i].width);
    cell_h = std::max(cell_h, images[i].height);
  }
  const int n = static_cast<int>(images.size());
  const int cols = std::min(columns, n);
  const int rows = (n + cols - 1) / cols;
  Image out =
      filled(cols * cell_w + (cols - 1) * gap_px, rows * cell_h + (rows - 1) * gap_px, gap_color);
  for (int i = 0; i < n; ++i) {
    const Image& img = images[i];
    const int cx = (i % cols) * (cell_w + gap_px), cy = (i / cols) * (cell_h + gap_px);
    blit(img, cx + (cell_w - img.width) / 2, cy + (cell_h - img.height) / 2, &out);
  }
  return out;
}

}  // namespace skinbot::report::video
