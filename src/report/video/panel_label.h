#pragma once
/// Titles and times on video panels: every frame of a report video says what it shows and when.
#include <optional>
#include <string>

#include "report/image.h"

namespace skinbot::report::video {

/// "t = 1.25 s": the time with two decimals (seconds).
std::string panelTimeText(double time_s);

/// Cap height (px) of panel text in a frame `height` px high: 3 % of it, 8 to 22 px.
double panelTextHeight(int height);

/// Writes `title` at the top-left corner of `frame` and, when given, panelTimeText(time_s) at
/// the top-right corner (on the line below when it would run into the title), both on a
/// translucent white backing (render/overlay_text.h). A title wider than the frame is drawn
/// smaller (capitals down to 6 px), then clipped. An empty title is skipped.
/// Throws Error(kBadInput) for an empty frame.
void labelPanel(Image* frame, const std::string& title, std::optional<double> time_s);

}  // namespace skinbot::report::video
