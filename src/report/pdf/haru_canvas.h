#pragma once
/// report::Canvas on a libharu page: vector drawing of plots inside a PDF report.
/// hpdf.h stays in the .cpp, so libharu handles (HPDF_Page, HPDF_Font: pointer typedefs)
/// are passed as void*.
#include "report/plot/canvas.h"

namespace skinbot::report {

class HaruCanvas final : public Canvas {
 public:
  /// page: an HPDF_Page; regular/bold: HPDF_Font handles (UTF-8 encoded) used for text;
  /// page_height in points (device y is flipped: PDF y = page_height - y).
  /// The caller checks libharu's error state after drawing (see PdfDocument).
  HaruCanvas(void* page, void* regular, void* bold, double page_height);

  void polyline(std::span<const Point2> points, const Stroke& stroke) override;
  void rect(const DeviceRect& r, std::optional<Rgb> fill, std::optional<Stroke> stroke) override;
  void text(Point2 anchor, std::string_view text, const TextStyle& style) override;
  [[nodiscard]] double textWidth(std::string_view text, double size, bool bold) const override;
  void pushClip(const DeviceRect& r) override;
  void popClip() override;

 private:
  void setStroke(const Stroke& s);
  void* page_;
  void* regular_;
  void* bold_;
  double page_height_;
};

/// Advance width in points of UTF-8 `text` in libharu font `font` (an HPDF_Font) at `size`.
double haruTextWidth(void* font, std::string_view text, double size);

}  // namespace skinbot::report
