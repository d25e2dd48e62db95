#pragma once
/// Compact blobs in a mask of differing pixels: the mask is eroded by a k x k square and every
/// 8-connected component of the mask that keeps a pixel after the erosion is a blob. A 7 x 7
/// square leaves a 5 x 5 core under a 3 x 3 erosion; a line 1 or 2 px wide, an anti-aliased
/// edge that moved by a pixel, or scattered single pixels leave nothing.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace skinbot::report {

/// One connected component of differing pixels that survives the erosion. Pixel coordinates,
/// x to the right and y down from the top-left pixel; the box is inclusive.
struct DiffBlob {
  int x0 = 0, y0 = 0;      ///< top-left corner of the bounding box (px)
  int x1 = 0, y1 = 0;      ///< bottom-right corner of the bounding box, inclusive (px)
  size_t pixels = 0;       ///< differing pixels in the component (before erosion)
  size_t core_pixels = 0;  ///< pixels of the component left after the erosion (>= 1)
  [[nodiscard]] int width() const { return x1 - x0 + 1; }
  [[nodiscard]] int height() const { return y1 - y0 + 1; }
};

/// Mask erosion by a `size` x `size` square (size odd, >= 1; 1 returns the mask): a pixel stays
/// set when every pixel of the square centred on it is set; pixels outside the image count as
/// not set. `mask` holds width * height values (row-major, top row first), 0 = not set.
/// Throws Error(kBadInput) for an even or non-positive size or a mask of the wrong length.
std::vector<std::uint8_t> erodeMask(const std::vector<std::uint8_t>& mask, int width, int height,
                                    int size);

/// The blobs of `mask` (see the file comment) for erosion size `erosion` (odd, >= 1), largest
/// first (by pixels; ties in reading order of their first core pixel). Throws like erodeMask.
std::vector<DiffBlob> findBlobs(const std::vector<std::uint8_t>& mask, int width, int height,
                                int erosion);

}  // namespace skinbot::report
