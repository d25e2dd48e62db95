#include "report/video/panel_label.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "report/render/overlay_text.h"

namespace skinbot::report::video {

std::string panelTimeText(double time_s) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "t = %.2f s", time_s);
  return buf;
}

double panelTextHeight(int height) { return std::clamp(0.03 * height, 8.0, 22.0); }

void labelPanel(Image* frame, const std::string& title, std::optional<double> time_s) {
  if (frame == nullptr || frame->empty()) throwBadInput("labelPanel: the frame is empty");
  render::TextStyle style;
  style.height_px = panelTextHeight(frame->height);
  style.backing_opacity = 0.7;
  const int margin = static_cast<int>(std::lround(0.8 * style.height_px));
  const int baseline = margin + static_cast<int>(std::lround(style.height_px));
  int title_right = 0;  // right end of the title's ink (px)
  if (!title.empty()) {
    // A title wider than the frame is drawn smaller (down to 6 px capitals) rather than cut.
    const int avail = frame->width - 2 * margin;
    const int w = render::measureText(title, style).width;
    if (w > avail && avail > 0) style.height_px = std::max(6.0, style.height_px * avail / w);
    render::drawText(frame, title, margin, baseline, style);
    title_right = margin + render::measureText(title, style).width;
  }
  if (time_s) {
    const std::string t = panelTimeText(*time_s);
    style.height_px = panelTextHeight(frame->height);
    style.align = render::TextAlign::kRight;
    // On the title's line when both fit with a gap between them, else on the line below.
    const bool fits =
        title_right + 2 * margin + render::measureText(t, style).width <= frame->width - margin;
    const int y = fits ? baseline : baseline + static_cast<int>(std::lround(1.7 * style.height_px));
    render::drawText(frame, t, frame->width - margin, y, style);
  }
}

}  // namespace skinbot::report::video
