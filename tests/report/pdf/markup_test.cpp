#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "report/pdf/markup.h"
#include "report/pdf/text_wrap.h"

using namespace skinbot;
using namespace skinbot::report;

namespace {

std::vector<MarkupLine> linesOf(const std::string& text) {
  std::vector<MarkupLine> out;
  size_t start = 0;
  int n = 1;
  while (true) {
    const size_t e = text.find('\n', start);
    out.push_back({text.substr(start, e == std::string::npos ? e : e - start), 100 + n++});
    if (e == std::string::npos) break;
    start = e + 1;
  }
  return out;
}

Markup parse(const std::string& text) { return parseMarkup(linesOf(text), "m.mustache"); }

std::string markupErrorOf(const std::string& text) {
  try {
    parse(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

template <class T>
const T& as(const Markup& m, size_t i) {
  const T* p = std::get_if<T>(&m.blocks.at(i).content);
  if (!p) throw std::runtime_error("block " + std::to_string(i) + " has another type");
  return *p;
}

}  // namespace

TEST(PdfMarkup, ParsesEveryBlockKind) {
  const Markup m = parse(
      "::: cover\ntitle: T\nsubtitle: S\ndate: D\nline: L1\nimage: c.png\n:::\n"
      "# Title\n## Section\n### Sub\n"
      "para one\ncontinues **bold** here\n\nsecond para\n"
      "- a\n  - b\n  continued\n"
      "Table: Cap\n| h1 | h2 |\n|---|--:|\n| 1 | x |\n| 2 |\n"
      "![Front](r/front.png){width=0.3}\n![Side](r/side.png)\n\n"
      "[[plot:torque|Knee torque]]{width=0.8}\n\\pagebreak\n[[plot:com]]");
  ASSERT_EQ(m.blocks.size(), 12u);
  const Cover& c = as<Cover>(m, 0);
  EXPECT_EQ(c.title, "T");
  EXPECT_EQ(c.subtitle, "S");
  EXPECT_EQ(c.date, "D");
  ASSERT_EQ(c.lines.size(), 1u);
  EXPECT_EQ(*c.image, "c.png");
  EXPECT_EQ(as<Heading>(m, 1).level, 1);
  EXPECT_EQ(as<Heading>(m, 2).level, 2);
  EXPECT_EQ(as<Heading>(m, 3).text, "Sub");
  EXPECT_EQ(as<Paragraph>(m, 4).text, "para one continues **bold** here");
  EXPECT_EQ(m.blocks[4].template_line, 111);
  EXPECT_EQ(as<Paragraph>(m, 5).text, "second para");
  const BulletList& b = as<BulletList>(m, 6);
  ASSERT_EQ(b.items.size(), 2u);
  EXPECT_EQ(b.items[1].level, 1);
  EXPECT_EQ(b.items[1].text, "b continued");
  const Table& t = as<Table>(m, 7);
  EXPECT_EQ(t.caption, "Cap");
  EXPECT_EQ(t.header, (std::vector<std::string>{"h1", "h2"}));
  EXPECT_EQ(t.align[1], ColumnAlign::kRight);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[1], (std::vector<std::string>{"2", ""}));
  const FigureRow& f = as<FigureRow>(m, 8);
  ASSERT_EQ(f.images.size(), 2u);
  EXPECT_DOUBLE_EQ(f.images[0].width, 0.3);
  EXPECT_DOUBLE_EQ(f.images[1].width, 0.5);
  EXPECT_EQ(f.images[1].path, "r/side.png");
  const PlotRef& p = as<PlotRef>(m, 9);
  EXPECT_EQ(p.name, "torque");
  EXPECT_EQ(p.caption, "Knee torque");
  EXPECT_DOUBLE_EQ(p.width, 0.8);
  as<PageBreak>(m, 10);
  EXPECT_EQ(as<PlotRef>(m, 11).caption, "");
}

TEST(PdfMarkup, InlineSpans) {
  const std::vector<Span> s = parseInline("a **b** `c` \\*d\\* **open");
  ASSERT_EQ(s.size(), 5u);
  EXPECT_EQ(s[0].text, "a ");
  EXPECT_TRUE(s[1].bold);
  EXPECT_EQ(s[1].text, "b");
  EXPECT_TRUE(s[3].mono);
  EXPECT_EQ(s[4].text, " *d* **open");
}

TEST(PdfMarkup, ErrorsNameTheTemplateLineAndProblem) {
  std::string e = markupErrorOf("ok\n#### deep");
  EXPECT_NE(e.find("m.mustache' line 102"), std::string::npos) << e;
  EXPECT_NE(e.find("###"), std::string::npos) << e;
  e = markupErrorOf("![cap](a.png){width=1.5}");
  EXPECT_NE(e.find("(0, 1]"), std::string::npos) << e;
  e = markupErrorOf("![cap] (a.png)");
  EXPECT_NE(e.find("![caption](path)"), std::string::npos) << e;
  e = markupErrorOf("| a | b |\n| 1 | 2 | 3 |");
  EXPECT_NE(e.find("line 102"), std::string::npos) << e;
  EXPECT_NE(e.find("3 cells"), std::string::npos) << e;
  e = markupErrorOf("::: cover\ntitle: x\n");
  EXPECT_NE(e.find("not closed"), std::string::npos) << e;
  e = markupErrorOf("::: cover\ncolour: red\n:::");
  EXPECT_NE(e.find("unknown cover key 'colour'"), std::string::npos) << e;
  e = markupErrorOf("::: sidebar\n:::");
  EXPECT_NE(e.find("sidebar"), std::string::npos) << e;
  e = markupErrorOf("Table: lonely\n\ntext");
  EXPECT_NE(e.find("followed by a table"), std::string::npos) << e;
  e = markupErrorOf("[[plot:]]");
  EXPECT_NE(e.find("plot name is empty"), std::string::npos) << e;
}

namespace {
/// 0.6 em per byte, bold 0.7 em: enough to test line breaking.
class ByteMeasure final : public TextMeasure {
 public:
  [[nodiscard]] double width(std::string_view t, PdfFont f, double size) const override {
    return (f == PdfFont::kBold ? 0.7 : 0.6) * size * static_cast<double>(t.size());
  }
};
}  // namespace

TEST(PdfTextWrap, LinesFitAndKeepEveryWord) {
  const ByteMeasure m;
  const std::string text =
      "The frame-by-frame optimization keeps **every motor within 1.96 N·m**, and the "
      "centre of pressure inside the support polygon; `code_like_identifier_that_is_long` "
      "Supercalifragilisticexpialidociousandthensomemoretomakeitlong ends.";
  for (double max_w : {60.0, 90.0, 150.0, 400.0}) {
    const std::vector<TextLine> lines = wrapInline(text, false, 10.0, max_w, m);
    std::string joined;
    for (const TextLine& L : lines) {
      EXPECT_LE(L.width, max_w + 1e-9);
      for (const TextRun& r : L.runs) {
        if (!joined.empty() && joined.back() != ' ') joined += ' ';
        joined += r.text;
      }
    }
    // Same words in the same order (cut words rejoin without spaces).
    std::string a, b;
    for (char c : plainText(text))
      if (c != ' ') a += c;
    for (char c : joined)
      if (c != ' ') b += c;
    EXPECT_EQ(a, b) << "max width " << max_w;
  }
  // Glued words stay on one line: "**bold**," never breaks before the comma.
  for (const TextLine& L : wrapInline("aaaa **bbbb**, cccc", false, 10.0, 60.0, m))
    ASSERT_FALSE(!L.runs.empty() && L.runs.front().text.front() == ',');
}
