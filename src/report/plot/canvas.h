#pragma once
/// A tiny drawing interface shared by the plot back-ends (libharu page, OpenCV raster).
/// Layout code computes everything in device space and draws through this interface, so
/// the PDF figure and the PNG figure of a plot have the same geometry.
///
/// Device space: x to the right, y DOWN, origin at the top-left corner of the drawing
/// surface; units are points (1/72 inch) on a PDF page and pixels in a raster.
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace skinbot::report {

/// An 8-bit sRGB colour.
struct Rgb {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

/// A point in device space (see the file comment).
struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

/// An axis-aligned rectangle in device space; `top` is the smaller y.
struct DeviceRect {
  double left = 0.0;
  double top = 0.0;
  double width = 0.0;
  double height = 0.0;
  [[nodiscard]] double right() const { return left + width; }
  [[nodiscard]] double bottom() const { return top + height; }
};

/// How a stroke looks. `width` in device units; `dashed` uses a dash pattern scaled with
/// the width (about 4 width on, 2.5 width off).
struct Stroke {
  Rgb colour;
  double width = 1.0;
  bool dashed = false;
};

/// Where the anchor point of a text lies along the writing direction.
enum class TextAlign { kLeft, kCenter, kRight };

/// How a text looks. `size` is the font size (em) in device units. `vertical` rotates the
/// text by 90 degrees counter-clockwise (it reads bottom to top, as a y-axis label).
struct TextStyle {
  double size = 10.0;
  Rgb colour;
  bool bold = false;
  TextAlign align = TextAlign::kLeft;
  bool vertical = false;
};

/// Cap height of the plot font as a fraction of the font size (DejaVu Sans: 729/1000);
/// raster back-ends scale their fonts so that capitals have this height too.
inline constexpr double kCapHeight = 0.729;

/// The drawing interface. All coordinates are device space; text is UTF-8.
class Canvas {
 public:
  virtual ~Canvas() = default;

  /// Draws an open polyline through `points` (at least 2 to draw anything).
  virtual void polyline(std::span<const Point2> points, const Stroke& stroke) = 0;

  /// Fills and/or strokes a rectangle (either may be absent).
  virtual void rect(const DeviceRect& r, std::optional<Rgb> fill, std::optional<Stroke> stroke) = 0;

  /// Draws `text` with its baseline through `anchor` (for vertical text the baseline is the
  /// vertical line x = anchor.x and the glyphs extend to smaller x). `style.align` places the
  /// anchor at the start, middle or end of the text along the writing direction.
  virtual void text(Point2 anchor, std::string_view text, const TextStyle& style) = 0;

  /// Advance width of `text` at font size `size` in device units.
  [[nodiscard]] virtual double textWidth(std::string_view text, double size, bool bold) const = 0;

  /// Restricts subsequent drawing to `r` until the matching popClip(). Not nested.
  virtual void pushClip(const DeviceRect& r) = 0;
  virtual void popClip() = 0;

  /// Convenience: a straight segment.
  void line(Point2 a, Point2 b, const Stroke& stroke) {
    const Point2 pts[2] = {a, b};
    polyline(pts, stroke);
  }
};

}  // namespace skinbot::report
