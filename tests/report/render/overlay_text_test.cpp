// asciiText spellings and drawText placement (alignment, backing box, clipping).
#include "report/render/overlay_text.h"

#include <gtest/gtest.h>

#include "core/error.h"

using namespace skinbot;
using namespace skinbot::report;
using namespace skinbot::report::render;

namespace {

// Columns [x_lo, x_hi] that hold a pixel darker than `level` (grey level), or {-1, -1}.
std::pair<int, int> inkColumns(const Image& img, int level = 128) {
  int lo = -1, hi = -1;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (img.at(x, y)[1] < level) {
        if (lo < 0 || x < lo) lo = x;
        hi = std::max(hi, x);
      }
  return {lo, hi};
}

}  // namespace

TEST(OverlayText, AsciiSpellings) {
  EXPECT_EQ(asciiText("max 1.96 N·m"), "max 1.96 N*m");
  EXPECT_EQ(asciiText("4.20 µm"), "4.20 um");
  EXPECT_EQ(asciiText("70°"), "70 deg");
  EXPECT_EQ(asciiText("2.50 × 10⁻⁵ Pa"), "2.50 x 10^-5 Pa");
  EXPECT_EQ(asciiText("m² and m³"), "m^2 and m^3");
  EXPECT_EQ(asciiText("Beetle — walk"), "Beetle - walk");
  EXPECT_EQ(asciiText("日本"), "??");
  EXPECT_EQ(asciiText("plain"), "plain");
}

TEST(OverlayText, AlignmentBackingAndClipping) {
  TextStyle style;
  style.height_px = 12;
  const TextExtent e = measureText("t = 1.25 s", style);
  EXPECT_GT(e.width, 50);
  EXPECT_NEAR(e.height, 12, 2);

  Image left(200, 40, 255);
  drawText(&left, "t = 1.25 s", 10, 25, style);
  const auto [l0, l1] = inkColumns(left);
  EXPECT_NEAR(l0, 10, 3);
  EXPECT_NEAR(l1, 10 + e.width, 3);

  Image right(200, 40, 255);
  style.align = TextAlign::kRight;
  drawText(&right, "t = 1.25 s", 190, 25, style);
  const auto [r0, r1] = inkColumns(right);
  EXPECT_NEAR(r1, 190, 3);
  EXPECT_NEAR(r0, 190 - e.width, 3);

  // A backing box lightens a dark background around the text.
  Image dark(200, 40, 0);
  style.backing_opacity = 0.7;
  drawText(&dark, "t = 1.25 s", 190, 25, style);
  EXPECT_GT(dark.at(190 - e.width / 2, 25 - e.height - 1)[0], 150);
  EXPECT_EQ(dark.at(5, 5)[0], 0);

  // Text running off the image is clipped, not an error.
  Image small(20, 10, 255);
  EXPECT_NO_THROW(drawText(&small, "a long label", -30, 8, style));
  style.height_px = 0;
  EXPECT_THROW(drawText(&small, "x", 0, 8, style), Error);
  Image empty;
  style.height_px = 10;
  EXPECT_THROW(drawText(&empty, "x", 0, 8, style), Error);
}
