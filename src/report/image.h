#pragma once
/// 8-bit RGB images, top row first, no alpha (PNGs, video frames, PDF figures).
#include <cstdint>
#include <filesystem>
#include <vector>

namespace skinbot::report {

/// An 8-bit RGB image stored row-major, top row first: pixel (x, y) starts at
/// rgb[3 * (y * width + x)].
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;

  Image() = default;
  Image(int w, int h, std::uint8_t fill = 255)
      : width(w), height(h), rgb(static_cast<size_t>(w) * h * 3, fill) {}
  [[nodiscard]] bool empty() const { return width == 0 || height == 0; }
  [[nodiscard]] std::uint8_t* at(int x, int y) {
    return &rgb[3 * (static_cast<size_t>(y) * width + x)];
  }
  [[nodiscard]] const std::uint8_t* at(int x, int y) const {
    return &rgb[3 * (static_cast<size_t>(y) * width + x)];
  }
};

/// Writes an 8-bit RGB PNG atomically (deterministic bytes for identical pixels).
/// Throws Error(kIo) naming the path on failure.
void writePng(const std::filesystem::path& path, const Image& image);

/// Reads a PNG or JPEG into 8-bit RGB (alpha dropped, grey expanded). The header's size is
/// checked before decoding (io/input_limits.h: SKINBOT_MAX_IMAGE_PIXELS, 8192² by default).
/// Throws Error(kIo) "cannot read image '<path>': ..." when it is missing, neither PNG nor JPEG
/// or cannot be decoded, Error(kBadInput) naming the limit when it declares too many pixels.
Image readImage(const std::filesystem::path& path);

}  // namespace skinbot::report
