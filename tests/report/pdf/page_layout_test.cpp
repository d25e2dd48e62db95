#include <gtest/gtest.h>

#include <string>

#include "report/pdf/page_layout.h"

using namespace skinbot::report;

namespace {

/// 0.55 em per byte (0.62 bold): a stand-in for the PDF fonts.
class LayoutByteMeasure final : public TextMeasure {
 public:
  [[nodiscard]] double width(std::string_view t, PdfFont f, double size) const override {
    return (f == PdfFont::kBold ? 0.62 : 0.55) * size * static_cast<double>(t.size());
  }
};

Markup longDocument() {
  std::vector<MarkupLine> lines;
  auto add = [&](const std::string& s) {
    lines.push_back({s, static_cast<int>(lines.size()) + 1});
  };
  add("# Layout test");
  // Sections of varying length, so headings start at many heights on the page (some near
  // the bottom, where keep-with-next has to move them).
  for (int sec = 0; sec < 24; ++sec) {
    add("## Section " + std::to_string(sec));
    for (int p = 0; p < 1 + (sec * 5) % 7; ++p) {
      std::string para;
      for (int w = 0; w < 6 + 9 * ((sec + p) % 4); ++w) para += (w % 7 ? "word " : "**bold** ");
      add(para);
      add("");
    }
    add("### Details");
    add("- first item with some text that is long enough to wrap around the line end at least "
        "once");
    add("  - nested item");
    add("");
    if (sec % 4 == 0) {
      add("Table: Numbers");
      add("| name | value | a long header that has to wrap somewhere |");
      add("|---|---|---|");
      for (int r = 0; r < 8 + 4 * sec; ++r)
        add("| row " + std::to_string(r) + " | " + std::to_string(r * 1.5) + " | text |");
      add("");
    }
  }
  return parseMarkup(lines, "layout");
}

}  // namespace

TEST(PdfPageLayout, TextStaysInsideTheMarginsAndHeadingsStayWithTheirText) {
  const LayoutByteMeasure m;
  PageStyle st;
  const std::vector<LaidOutPage> pages = layoutPages(longDocument(), {}, {}, m, st);
  ASSERT_GE(pages.size(), 3u);
  const double left = st.margin_left, right = st.page_width - st.margin_right;
  const double top = st.margin_top, bottom = st.page_height - st.margin_bottom;
  int numbered_tables = 0;
  for (size_t pi = 0; pi < pages.size(); ++pi) {
    const TextOp* last_body = nullptr;
    bool footer = false;
    for (const PageOp& op : pages[pi].ops) {
      const auto* t = std::get_if<TextOp>(&op);
      if (!t) continue;
      const double x0 = t->baseline_start.x, x1 = x0 + m.width(t->text, t->font, t->size);
      EXPECT_GE(x0, left - 1e-6) << t->text;
      EXPECT_LE(x1, right + 1e-6) << t->text;
      const double y = t->baseline_start.y;
      const bool in_body = y > top && y <= bottom;
      if (!in_body) {
        // Running header above the text area, footer below it.
        EXPECT_TRUE(y < top - 10 || y > bottom + 10) << t->text << " at y=" << y;
        footer = footer || t->text == "page " + std::to_string(pi + 1) + " of " +
                                          std::to_string(pages.size());
        continue;
      }
      if (t->text.rfind("Table ", 0) == 0) ++numbered_tables;
      last_body = t;
    }
    EXPECT_TRUE(footer) << "page " << pi + 1 << " has no 'page N of M'";
    ASSERT_NE(last_body, nullptr);
    if (pi + 1 < pages.size())
      EXPECT_LE(last_body->size, st.body_size + 1e-9)
          << "page " << pi + 1 << " ends with a heading: " << last_body->text;
  }
  EXPECT_EQ(numbered_tables, 6);  // sections 0, 4, ..., 20
  // Bookmarks: every section and subsection.
  int sections = 0, subsections = 0;
  for (const LaidOutPage& p : pages)
    for (const OutlineEntry& e : p.outline) (e.level == 2 ? sections : subsections)++;
  EXPECT_EQ(sections, 24);
  EXPECT_EQ(subsections, 24);
}

TEST(PdfPageLayout, CoverHasNoRunningHeaderButCountsAsAPage) {
  const LayoutByteMeasure m;
  const Markup doc =
      parseMarkup({{"::: cover", 1}, {"title: Cover title", 2}, {":::", 3}, {"text", 4}}, "c");
  const std::vector<LaidOutPage> pages = layoutPages(doc, {}, {}, m, PageStyle{});
  ASSERT_EQ(pages.size(), 2u);
  EXPECT_TRUE(pages[0].cover);
  bool page2 = false;
  for (const PageOp& op : pages[0].ops)
    if (const auto* t = std::get_if<TextOp>(&op))
      EXPECT_EQ(t->text.find("page "), std::string::npos);
  for (const PageOp& op : pages[1].ops)
    if (const auto* t = std::get_if<TextOp>(&op)) page2 = page2 || t->text == "page 2 of 2";
  EXPECT_TRUE(page2);
  EXPECT_EQ(documentTitle(doc), "Cover title");
}

TEST(PdfPageLayout, AHeadingNeverEndsAPage) {
  // A paragraph of k lines pushes the heading to every height near the page bottom.
  const LayoutByteMeasure m;
  for (int k = 30; k <= 62; ++k) {
    std::string para;
    for (int w = 0; w < 8 * k; ++w) para += "xxxxxxxxx ";  // 8 words per line at 10 pt
    const Markup doc =
        parseMarkup({{para, 1}, {"", 2}, {"## Heading", 3}, {"", 4}, {"after", 5}}, "k");
    const std::vector<LaidOutPage> pages = layoutPages(doc, {}, {}, m, PageStyle{});
    bool found = false;
    for (const LaidOutPage& p : pages) {
      bool heading = false, after = false;
      for (const PageOp& op : p.ops)
        if (const auto* t = std::get_if<TextOp>(&op)) {
          heading = heading || (t->size > 12.0 && t->text.find("Heading") != std::string::npos);
          after = after || (heading && t->text == "after");
        }
      if (heading) {
        found = true;
        EXPECT_TRUE(after) << "k=" << k << ": heading left alone at the bottom of a page";
      }
    }
    EXPECT_TRUE(found);
  }
}

TEST(PdfPageLayout, ATablePageBreakNeverLeavesALoneRow) {
  // Tables of every length from 2 to 70 rows after paragraphs of every length: wherever a
  // table breaks, at least two of its rows are on each side of the break.
  const LayoutByteMeasure m;
  PageStyle st;
  int breaks = 0;
  for (int intro = 0; intro < 12; ++intro)
    for (int n = 2; n <= 70; n += 3) {
      std::vector<MarkupLine> lines;
      auto add = [&](const std::string& s) {
        lines.push_back({s, static_cast<int>(lines.size()) + 1});
      };
      add("# Widows");
      for (int p = 0; p < 3 * intro; ++p) {
        add("A paragraph of words that fills a few lines of the page before the table starts.");
        add("");
      }
      add("| item | value |");
      add("|---|--:|");
      for (int r = 0; r < n; ++r)
        add("| row" + std::to_string(r) + " | " + std::to_string(r) + " |");
      const std::vector<LaidOutPage> pages =
          layoutPages(parseMarkup(lines, "widows"), {}, {}, m, st);
      std::vector<int> rows_per_page;
      for (const LaidOutPage& p : pages) {
        int k = 0;
        for (const PageOp& op : p.ops)
          if (const auto* t = std::get_if<TextOp>(&op); t && t->text.rfind("row", 0) == 0) ++k;
        if (k > 0) rows_per_page.push_back(k);
      }
      int total = 0;
      for (int k : rows_per_page) total += k;
      ASSERT_EQ(total, n) << "intro " << intro << ", rows " << n;
      if (rows_per_page.size() > 1) ++breaks;
      for (int k : rows_per_page)
        EXPECT_GE(k, 2) << "intro " << intro << ", rows " << n << ": a lone row on a page";
    }
  EXPECT_GT(breaks, 20) << "the sweep must break tables";
}
