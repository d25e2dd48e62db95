#include "report/pdf/haru_canvas.h"

#include <hpdf.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace skinbot::report {
namespace {
HPDF_REAL c01(std::uint8_t v) { return static_cast<HPDF_REAL>(v / 255.0); }
HPDF_REAL f(double v) { return static_cast<HPDF_REAL>(v); }
}  // namespace

double haruTextWidth(void* font, std::string_view text, double size) {
  if (text.empty()) return 0.0;
  const HPDF_TextWidth tw = HPDF_Font_TextWidth(static_cast<HPDF_Font>(font),
                                                reinterpret_cast<const HPDF_BYTE*>(text.data()),
                                                static_cast<HPDF_UINT>(text.size()));
  return tw.width * size / 1000.0;
}

HaruCanvas::HaruCanvas(void* page, void* regular, void* bold, double page_height)
    : page_(page), regular_(regular), bold_(bold), page_height_(page_height) {}

void HaruCanvas::setStroke(const Stroke& s) {
  auto page = static_cast<HPDF_Page>(page_);
  HPDF_Page_SetRGBStroke(page, c01(s.colour.r), c01(s.colour.g), c01(s.colour.b));
  HPDF_Page_SetLineWidth(page, f(s.width));
  if (s.dashed) {
    // libharu 2.3 takes the dash pattern as const HPDF_UINT16*: whole points only.
    const HPDF_UINT16 pattern[2] = {
        static_cast<HPDF_UINT16>(std::max(2.0, std::round(4.0 * s.width))),
        static_cast<HPDF_UINT16>(std::max(2.0, std::round(2.5 * s.width)))};
    HPDF_Page_SetDash(page, pattern, 2, 0);
  } else {
    HPDF_Page_SetDash(page, nullptr, 0, 0);
  }
}

void HaruCanvas::polyline(std::span<const Point2> pts, const Stroke& stroke) {
  if (pts.size() < 2) return;
  auto page = static_cast<HPDF_Page>(page_);
  setStroke(stroke);
  HPDF_Page_SetLineJoin(page, HPDF_ROUND_JOIN);
  HPDF_Page_SetLineCap(page, HPDF_BUTT_END);
  HPDF_Page_MoveTo(page, f(pts[0].x), f(page_height_ - pts[0].y));
  for (size_t i = 1; i < pts.size(); ++i)
    HPDF_Page_LineTo(page, f(pts[i].x), f(page_height_ - pts[i].y));
  HPDF_Page_Stroke(page);
}

void HaruCanvas::rect(const DeviceRect& r, std::optional<Rgb> fill, std::optional<Stroke> stroke) {
  if (!fill && !stroke) return;
  auto page = static_cast<HPDF_Page>(page_);
  if (fill) HPDF_Page_SetRGBFill(page, c01(fill->r), c01(fill->g), c01(fill->b));
  if (stroke) {
    setStroke(*stroke);
    HPDF_Page_SetLineJoin(page, HPDF_MITER_JOIN);
  }
  HPDF_Page_Rectangle(page, f(r.left), f(page_height_ - r.bottom()), f(r.width), f(r.height));
  if (fill && stroke)
    HPDF_Page_FillStroke(page);
  else if (fill)
    HPDF_Page_Fill(page);
  else
    HPDF_Page_Stroke(page);
}

void HaruCanvas::text(Point2 anchor, std::string_view text, const TextStyle& st) {
  if (text.empty()) return;
  auto page = static_cast<HPDF_Page>(page_);
  void* font = st.bold ? bold_ : regular_;
  const double wd = haruTextWidth(font, text, st.size);
  const double shift = st.align == TextAlign::kLeft     ? 0.0
                       : st.align == TextAlign::kCenter ? wd / 2
                                                        : wd;
  const double px = anchor.x, py = page_height_ - anchor.y;
  const std::string s(text);
  HPDF_Page_BeginText(page);
  HPDF_Page_SetFontAndSize(page, static_cast<HPDF_Font>(font), f(st.size));
  HPDF_Page_SetRGBFill(page, c01(st.colour.r), c01(st.colour.g), c01(st.colour.b));
  if (st.vertical)
    HPDF_Page_SetTextMatrix(page, 0, 1, -1, 0, f(px), f(py - shift));
  else
    HPDF_Page_SetTextMatrix(page, 1, 0, 0, 1, f(px - shift), f(py));
  HPDF_Page_ShowText(page, s.c_str());
  HPDF_Page_EndText(page);
}

double HaruCanvas::textWidth(std::string_view text, double size, bool bold) const {
  return haruTextWidth(bold ? bold_ : regular_, text, size);
}

void HaruCanvas::pushClip(const DeviceRect& r) {
  auto page = static_cast<HPDF_Page>(page_);
  HPDF_Page_GSave(page);
  HPDF_Page_Rectangle(page, f(r.left), f(page_height_ - r.bottom()), f(r.width), f(r.height));
  HPDF_Page_Clip(page);
  HPDF_Page_EndPath(page);
}

void HaruCanvas::popClip() { HPDF_Page_GRestore(static_cast<HPDF_Page>(page_)); }

}  // namespace skinbot::report
