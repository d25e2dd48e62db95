#include "report/imgdiff/blobs.h"

#include <algorithm>
#include <string>

#include "core/error.h"

namespace skinbot::report {
namespace {

void checkArgs(const std::vector<std::uint8_t>& mask, int width, int height, int size,
               const char* who) {
  if (width < 0 || height < 0 || mask.size() != static_cast<size_t>(width) * height)
    throwBadInput(std::string(who) + ": mask holds " + std::to_string(mask.size()) +
                  " values, expected width * height = " + std::to_string(width) + " * " +
                  std::to_string(height));
  if (size < 1 || size % 2 == 0)
    throwBadInput(std::string(who) + ": erosion size must be odd and >= 1, got " +
                  std::to_string(size));
}

}  // namespace

std::vector<std::uint8_t> erodeMask(const std::vector<std::uint8_t>& mask, int width, int height,
                                    int size) {
  checkArgs(mask, width, height, size, "erodeMask");
  if (size == 1) return mask;
  const int r = size / 2;
  // Separable: a horizontal pass (run of `size` set pixels centred on x), then a vertical one.
  std::vector<std::uint8_t> row_pass(mask.size(), 0), out(mask.size(), 0);
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* m = &mask[static_cast<size_t>(y) * width];
    std::uint8_t* h = &row_pass[static_cast<size_t>(y) * width];
    int run = 0;  // set pixels ending at x (consecutive)
    for (int x = 0; x < width; ++x) {
      run = m[x] ? run + 1 : 0;
      // The window [x - 2r, x] is all set: its centre x - r survives the horizontal pass.
      if (run >= size) h[x - r] = 1;
    }
  }
  for (int x = 0; x < width; ++x) {
    int run = 0;
    for (int y = 0; y < height; ++y) {
      run = row_pass[static_cast<size_t>(y) * width + x] ? run + 1 : 0;
      if (run >= size) out[static_cast<size_t>(y - r) * width + x] = 1;
    }
  }
  return out;
}

std::vector<DiffBlob> findBlobs(const std::vector<std::uint8_t>& mask, int width, int height,
                                int erosion) {
  const std::vector<std::uint8_t> core = erodeMask(mask, width, height, erosion);
  std::vector<DiffBlob> blobs;
  std::vector<std::uint8_t> visited(mask.size(), 0);
  std::vector<int> stack;
  for (size_t seed = 0; seed < core.size(); ++seed) {
    if (!core[seed] || visited[seed]) continue;
    // Flood the 8-connected component of the (uneroded) mask that holds this core pixel.
    DiffBlob b;
    b.x0 = b.x1 = static_cast<int>(seed % width);
    b.y0 = b.y1 = static_cast<int>(seed / width);
    visited[seed] = 1;
    stack.assign(1, static_cast<int>(seed));
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      const int x = i % width, y = i / width;
      ++b.pixels;
      b.core_pixels += core[i];
      b.x0 = std::min(b.x0, x), b.x1 = std::max(b.x1, x);
      b.y0 = std::min(b.y0, y), b.y1 = std::max(b.y1, y);
      for (int ny = std::max(y - 1, 0); ny <= std::min(y + 1, height - 1); ++ny)
        for (int nx = std::max(x - 1, 0); nx <= std::min(x + 1, width - 1); ++nx) {
          const int j = ny * width + nx;
          if (mask[j] && !visited[j]) {
            visited[j] = 1;
            stack.push_back(j);
          }
        }
    }
    blobs.push_back(b);
  }
  std::stable_sort(blobs.begin(), blobs.end(),
                   [](const DiffBlob& a, const DiffBlob& b) { return a.pixels > b.pixels; });
  return blobs;
}

}  // namespace skinbot::report
