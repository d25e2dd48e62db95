#pragma once
/// Text drawn onto finished images (colour-bar labels, video panel titles): OpenCV's Hershey
/// sans-serif font, anti-aliased, on an optional translucent backing box so it reads over any
/// render. The font has ASCII glyphs only; asciiText spells the report units in ASCII.
#include <string>
#include <string_view>

#include "core/types.h"
#include "report/image.h"

namespace skinbot::report::render {

/// `text` with the non-ASCII characters skinbot's reports use spelled in ASCII: "µ" -> "u",
/// "·" -> "*" ("N·m" -> "N*m"), "°" -> " deg", "×" -> "x", "−"/"–"/"—" -> "-", "⁻" and the
/// superscript digits -> "^" followed by plain characters ("10⁻⁵" -> "10^-5"); any other
/// non-ASCII character becomes "?".
std::string asciiText(std::string_view text);

/// Horizontal placement of a text relative to the x given to drawText.
enum class TextAlign { kLeft, kRight };

/// How a text is drawn.
struct TextStyle {
  double height_px = 12.0;              ///< cap height of the glyphs in pixels (> 0)
  Vec3 color = Vec3(0.12, 0.12, 0.14);  ///< sRGB in [0, 1]
  TextAlign align = TextAlign::kLeft;
  /// > 0: a box of the background colour at this opacity is blended in under the text first
  /// (padding a quarter of the height), so the text stays legible over geometry.
  double backing_opacity = 0.0;
  Vec3 backing_color = Vec3(1.0, 1.0, 1.0);
};

/// Size in pixels of asciiText(text) drawn with `style` (width, and height from the top of
/// the capitals to the baseline).
struct TextExtent {
  int width = 0;
  int height = 0;
};
TextExtent measureText(std::string_view text, const TextStyle& style);

/// Draws asciiText(text) with its baseline at y (px, y down) and its left or right end at x,
/// clipped to the image. Throws Error(kBadInput) for an empty or inconsistent image or a
/// non-positive height.
void drawText(Image* image, std::string_view text, int x, int y, const TextStyle& style);

}  // namespace skinbot::report::render
