// erodeMask and findBlobs against brute-force definitions and hand-made masks.
#include "report/imgdiff/blobs.h"

#include <gtest/gtest.h>

#include <random>

#include "core/error.h"

using namespace skinbot;
using namespace skinbot::report;

namespace {

using Mask = std::vector<std::uint8_t>;

// Brute force: every pixel of the size x size square is inside the image and set.
Mask erodeReference(const Mask& m, int w, int h, int size) {
  const int r = size / 2;
  Mask out(m.size(), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      bool all = true;
      for (int dy = -r; dy <= r && all; ++dy)
        for (int dx = -r; dx <= r && all; ++dx) {
          const int nx = x + dx, ny = y + dy;
          all = nx >= 0 && ny >= 0 && nx < w && ny < h && m[ny * w + nx];
        }
      out[y * w + x] = all;
    }
  return out;
}

void fillRect(Mask& m, int w, int x0, int y0, int x1, int y1) {  // inclusive
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) m[y * w + x] = 1;
}

}  // namespace

TEST(Blobs, ErosionMatchesBruteForceOnRandomMasks) {
  std::mt19937 rng(5);
  for (const auto& [w, h] : {std::pair{23, 17}, std::pair{5, 40}, std::pair{1, 1}}) {
    Mask m(static_cast<size_t>(w) * h);
    for (auto& v : m) v = rng() % 10 < 8;  // dense, so cores exist
    for (const int size : {1, 3, 5})
      EXPECT_EQ(erodeMask(m, w, h, size), erodeReference(m, w, h, size));
  }
}

TEST(Blobs, SquareLeavesItsCoreAndThinShapesVanish) {
  const int w = 40, h = 30;
  Mask m(w * h, 0);
  fillRect(m, w, 5, 5, 11, 11);    // 7 x 7
  fillRect(m, w, 20, 2, 38, 3);    // 19 x 2 line
  fillRect(m, w, 20, 10, 20, 28);  // 1 x 19 line
  fillRect(m, w, 30, 20, 31, 21);  // 2 x 2
  m[25 * w + 3] = 1;               // single pixel
  const Mask core = erodeMask(m, w, h, 3);
  size_t n = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      n += core[y * w + x];
      EXPECT_EQ(core[y * w + x] != 0, x >= 6 && x <= 10 && y >= 6 && y <= 10) << x << "," << y;
    }
  EXPECT_EQ(n, 25u);
  const auto blobs = findBlobs(m, w, h, 3);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_EQ(blobs[0].x0, 5);
  EXPECT_EQ(blobs[0].x1, 11);
  EXPECT_EQ(blobs[0].pixels, 49u);
  EXPECT_EQ(blobs[0].core_pixels, 25u);
  EXPECT_EQ(findBlobs(m, w, h, 1).size(), 5u);  // no erosion: every component
  EXPECT_TRUE(findBlobs(m, w, h, 9).empty());   // 7 x 7 has no 9 x 9 core
}

TEST(Blobs, ComponentKeepsItsThinAttachmentsAndDiagonalNeighbours) {
  const int w = 30, h = 20;
  Mask m(w * h, 0);
  fillRect(m, w, 2, 2, 4, 4);         // 3 x 3: one core pixel
  fillRect(m, w, 5, 3, 15, 3);        // a 1-px tail attached to it
  m[4 * w + 16] = m[5 * w + 17] = 1;  // diagonal continuation (8-connected)
  fillRect(m, w, 20, 10, 24, 14);     // a separate 5 x 5
  // Pixels outside the image count as unset: a 2 x 4 block on the left edge has no core (with
  // the border replicated it would).
  fillRect(m, w, 0, 15, 1, 18);
  const auto blobs = findBlobs(m, w, h, 3);
  ASSERT_EQ(blobs.size(), 2u);
  EXPECT_EQ(blobs[0].pixels, 25u);
  EXPECT_EQ(blobs[0].core_pixels, 9u);
  EXPECT_EQ(blobs[1].pixels, 9u + 11u + 2u);
  EXPECT_EQ(blobs[1].core_pixels, 1u);
  EXPECT_EQ(blobs[1].x0, 2);
  EXPECT_EQ(blobs[1].x1, 17);
  EXPECT_EQ(blobs[1].y0, 2);
  EXPECT_EQ(blobs[1].y1, 5);
  EXPECT_EQ(blobs[1].width(), 16);
  EXPECT_EQ(blobs[1].height(), 4);
}

TEST(Blobs, BadArgumentsThrow) {
  const Mask m(12, 0);
  EXPECT_THROW(erodeMask(m, 4, 3, 2), Error);
  EXPECT_THROW(erodeMask(m, 4, 3, 0), Error);
  EXPECT_THROW(erodeMask(m, 5, 3, 3), Error);
  EXPECT_THROW(findBlobs(m, 4, 3, -1), Error);
  EXPECT_TRUE(findBlobs(m, 4, 3, 3).empty());
}
