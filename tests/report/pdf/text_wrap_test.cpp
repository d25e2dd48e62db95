#include "report/pdf/text_wrap.h"

#include <gtest/gtest.h>

#include <string>

using namespace skinbot::report;

namespace {

/// Every character (byte) `per_char` points wide, in every font and size.
class FixedWidth final : public TextMeasure {
 public:
  explicit FixedWidth(double per_char) : per_char_(per_char) {}
  [[nodiscard]] double width(std::string_view text, PdfFont, double) const override {
    return per_char_ * static_cast<double>(text.size());
  }

 private:
  double per_char_;
};

}  // namespace

TEST(PdfTextWrap, AWordExactlyAsWideAsTheLineIsNotCutByRounding) {
  // A table column is the widest word plus padding; the cell's line width is that column
  // less the padding, which rounding can leave a hair below the word's width.
  const std::string word = "skeletal_line";
  constexpr double kPad = 2 * 5.0;
  int rounding_cases = 0;
  for (int k = 0; k < 400; ++k) {
    const FixedWidth m(5.0 + 0.0137 * k);
    const double w = m.width(word, PdfFont::kRegular, 9.0);
    const double line = (w + kPad) - kPad;
    rounding_cases += line < w;
    const std::vector<TextLine> lines = wrapInline(word, false, 9.0, line, m);
    ASSERT_EQ(lines.size(), 1u) << "width " << w << ", line " << line;
    ASSERT_EQ(lines[0].runs.size(), 1u);
    EXPECT_EQ(lines[0].runs[0].text, word);
  }
  EXPECT_GT(rounding_cases, 0) << "the sweep must contain widths where rounding bites";
}

TEST(PdfTextWrap, LongWordsAreStillCutAndLinesStillBreak) {
  const FixedWidth m(5.0);
  // 13 characters = 65 points on a 40-point line: cut after 8 characters.
  const std::vector<TextLine> cut = wrapInline("skeletal_line", false, 9.0, 40.0, m);
  ASSERT_EQ(cut.size(), 2u);
  EXPECT_EQ(cut[0].runs[0].text, "skeletal");
  EXPECT_EQ(cut[1].runs[0].text, "_line");
  // Two words of 20 points and a 5-point space do not fit 44.9 points.
  EXPECT_EQ(wrapInline("abcd efgh", false, 9.0, 44.9, m).size(), 2u);
  EXPECT_EQ(wrapInline("abcd efgh", false, 9.0, 45.0, m).size(), 1u);
}
