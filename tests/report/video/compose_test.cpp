// Side-by-side and grid composition of frames.
#include <gtest/gtest.h>

#include "core/error.h"
#include "report/video/compose.h"

namespace skinbot::report::video {
namespace {

Image solid(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = img.at(x, y);
      p[0] = r, p[1] = g, p[2] = b;
    }
  return img;
}

bool isColor(const Image& img, int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  const std::uint8_t* p = img.at(x, y);
  return p[0] == r && p[1] == g && p[2] == b;
}

TEST(VideoCompose, SideBySidePadsTheShorterImage) {
  const Image a = solid(40, 30, 255, 0, 0), b = solid(20, 51, 0, 0, 255);
  const Image out = composeSideBySide(a, b, 6, Rgb8{10, 20, 30});
  EXPECT_EQ(out.width, 40 + 6 + 20);
  EXPECT_EQ(out.height, 51);
  // a is centred vertically: rows 10..39 (51 - 30 = 21, 10 above and 11 below).
  EXPECT_TRUE(isColor(out, 0, 10, 255, 0, 0));
  EXPECT_TRUE(isColor(out, 39, 39, 255, 0, 0));
  EXPECT_TRUE(isColor(out, 0, 9, 10, 20, 30));
  EXPECT_TRUE(isColor(out, 0, 40, 10, 20, 30));
  EXPECT_TRUE(isColor(out, 42, 25, 10, 20, 30));  // the gap
  EXPECT_TRUE(isColor(out, 46, 0, 0, 0, 255));
  EXPECT_TRUE(isColor(out, 65, 50, 0, 0, 255));
  EXPECT_EQ(composeSideBySide(a, a, 0).width, 80);
}

TEST(VideoCompose, GridTilesRowByRow) {
  const std::vector<Image> imgs = {solid(10, 10, 255, 0, 0), solid(10, 10, 0, 255, 0),
                                   solid(6, 4, 0, 0, 255)};
  const Image out = composeGrid(imgs, 2, 2, Rgb8{0, 0, 0});
  EXPECT_EQ(out.width, 2 * 10 + 2);
  EXPECT_EQ(out.height, 2 * 10 + 2);
  EXPECT_TRUE(isColor(out, 0, 0, 255, 0, 0));
  EXPECT_TRUE(isColor(out, 12, 0, 0, 255, 0));
  EXPECT_TRUE(isColor(out, 2 + 0, 12 + 3, 0, 0, 255));  // 6x4 centred in the 10x10 cell
  EXPECT_TRUE(isColor(out, 1, 12 + 3, 0, 0, 0));
  EXPECT_TRUE(isColor(out, 15, 15, 0, 0, 0));  // empty cell
  EXPECT_EQ(composeGrid(imgs, 5, 0).width, 10 * 3);
}

TEST(VideoCompose, RejectsBadInput) {
  EXPECT_THROW(composeSideBySide(Image(), solid(2, 2, 0, 0, 0), 1), Error);
  EXPECT_THROW(composeSideBySide(solid(2, 2, 0, 0, 0), solid(2, 2, 0, 0, 0), -1), Error);
  EXPECT_THROW(composeGrid({}, 2), Error);
  EXPECT_THROW(composeGrid({solid(2, 2, 0, 0, 0)}, 0), Error);
}

}  // namespace
}  // namespace skinbot::report::video
