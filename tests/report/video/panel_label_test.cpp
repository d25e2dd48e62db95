// labelPanel: the title at the top-left, the time at the top-right, the rest untouched.
#include "report/video/panel_label.h"

#include <gtest/gtest.h>

#include "core/error.h"

using namespace skinbot;
using namespace skinbot::report;

namespace {

int darkIn(const Image& img, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) n += img.at(x, y)[1] < 128;
  return n;
}

}  // namespace

TEST(PanelLabel, TimeText) {
  EXPECT_EQ(video::panelTimeText(1.25), "t = 1.25 s");
  EXPECT_EQ(video::panelTimeText(0), "t = 0.00 s");
  EXPECT_EQ(video::panelTimeText(12.345), "t = 12.35 s");  // 12.345 is stored just above
}

TEST(PanelLabel, TitleTopLeftTimeTopRight) {
  for (const auto& [w, h] : {std::pair{1280, 720}, std::pair{320, 240}}) {
    Image frame(w, h, 255);
    video::labelPanel(&frame, "Beetle: simulation, skin stress", 0.5);
    const int band = static_cast<int>(3 * video::panelTextHeight(h));
    EXPECT_GT(darkIn(frame, 0, 0, w / 2, band), 30) << w << ": title";
    EXPECT_GT(darkIn(frame, 3 * w / 4, 0, w, band), 20) << w << ": time";
    EXPECT_EQ(darkIn(frame, 0, band, w, h), 0) << w << ": below the labels nothing changes";
    Image untitled(w, h, 255);
    video::labelPanel(&untitled, "", std::nullopt);
    EXPECT_EQ(darkIn(untitled, 0, 0, w, h), 0);
  }
  // A title too long for one line with the time: the time moves to the line below, so the
  // first line right of the title stays clear and the time's ink is lower.
  Image narrow(320, 180, 255);
  const std::string long_title = "Beetle-like quadruped: designed robot, turntable";
  video::labelPanel(&narrow, long_title, 0.5);
  const double th = video::panelTextHeight(180);
  const int line1 = static_cast<int>(0.8 * th + th);  // baseline of the first line
  int lowest_right_ink = 0;
  for (int y = 0; y < 180; ++y)
    for (int x = 260; x < 320; ++x)
      if (narrow.at(x, y)[1] < 128) lowest_right_ink = std::max(lowest_right_ink, y);
  EXPECT_GT(lowest_right_ink, line1 + th / 2) << "time below the title line";
  Image empty;
  EXPECT_THROW(video::labelPanel(&empty, "x", 1.0), Error);
}
