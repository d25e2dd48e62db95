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
  if (!title.empty()) render::drawText(frame, title, margin, baseline, style);
  if (time_s) {
    style.align = render::TextAlign::kRight;
    render::drawText(frame, panelTimeText(*time_s), frame->width - margin, baseline, style);
  }
}

}  // namespace skinbot::report::video
