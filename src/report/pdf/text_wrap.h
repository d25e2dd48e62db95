#pragma once
/// Line breaking of inline report markup (**bold**, `mono`) for the PDF layout.
#include <string>
#include <string_view>
#include <vector>

namespace skinbot::report {

enum class PdfFont { kRegular, kBold, kMono };

/// Text measurement in the fonts the pages will be drawn with.
class TextMeasure {
 public:
  virtual ~TextMeasure() = default;
  /// Advance width in points of UTF-8 `text` in `font` at `size` points.
  [[nodiscard]] virtual double width(std::string_view text, PdfFont font, double size) const = 0;
};

/// A word of inline text in one font.
struct InlineWord {
  std::string text;
  PdfFont font = PdfFont::kRegular;
  double w = 0.0;             ///< advance width, points
  bool space_before = false;  ///< separated from the previous word by white space
  bool cut_before = false;    ///< a piece of a word too wide for a line: may break, no space
};

/// A run of text in one font within a line; x from the line start, points.
struct TextRun {
  std::string text;
  PdfFont font = PdfFont::kRegular;
  double x = 0.0;
};

/// One output line.
struct TextLine {
  std::vector<TextRun> runs;
  double width = 0.0;  ///< points
};

/// Splits inline markup into words (white space separates words; a word glued to the next
/// span without a space, as in "**bold**,", keeps space_before = false). `bold` makes every
/// non-mono word bold (headings, table headers). `size` in points.
std::vector<InlineWord> inlineWords(std::string_view markup, bool bold, double size,
                                    const TextMeasure& measure);

/// Greedy line breaking into lines at most `max_width` points wide: breaks only at white
/// space, keeps glued words together, and cuts a word wider than a line between UTF-8
/// characters. Adjacent words in the same font become one run (widths are additive: the
/// PDF is drawn without kerning). Returns at least one (possibly empty) line.
std::vector<TextLine> wrapInline(std::string_view markup, bool bold, double size, double max_width,
                                 const TextMeasure& measure);

}  // namespace skinbot::report
