#pragma once
/// Composing report::Images into one frame (comparison videos, figure panels).
#include <cstdint>
#include <vector>

#include "report/image.h"

namespace skinbot::report::video {

/// An 8-bit sRGB colour.
struct Rgb8 {
  std::uint8_t r = 255, g = 255, b = 255;
};

/// Places `a` and `b` next to each other with a gap_px wide strip between them.
/// Output: (a.width + gap_px + b.width) x max(a.height, b.height); the shorter image is centred
/// vertically (odd remainder goes below) and the padding is filled with gap_color.
/// Throws Error(kBadInput) for an empty image or gap_px < 0.
Image composeSideBySide(const Image& a, const Image& b, int gap_px = 8, Rgb8 gap_color = Rgb8{});

/// Tiles `images` row by row into `columns` columns (fewer when there are fewer images; the
/// formulas below then use #images for columns). Every cell is max(width) x max(height)
/// of all images, images are centred in their cells, cells are separated by gap_px and empty
/// space is gap_color. Output: (columns * cell_w + (columns - 1) * gap_px) x
/// (rows * cell_h + (rows - 1) * gap_px) with rows = ceil(#images / columns).
/// Throws Error(kBadInput) for no images, an empty image, columns < 1 or gap_px < 0.
Image composeGrid(const std::vector<Image>& images, int columns, int gap_px = 8,
                  Rgb8 gap_color = Rgb8{});

}  // namespace skinbot::report::video
