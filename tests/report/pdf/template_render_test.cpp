#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "core/error.h"
#include "io/atomic_file.h"
#include "report/pdf/markup.h"
#include "report/pdf/template_render.h"

using namespace skinbot;
using namespace skinbot::report;
using nlohmann::json;

namespace {

template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

bool has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

std::string designTemplate() {
  return io::readFile(std::string(SKINBOT_SOURCE_DIR) + "/report_templates/design_report.mustache");
}

}  // namespace

TEST(PdfTemplate, FillsValuesSectionsAndInvertedSections) {
  const std::string t =
      "# {{robot}}\n"
      "{{#joints}}joints: {{joints}}{{/joints}}{{^joints}}joints: not yet computed{{/joints}}\n"
      "{{#weight_kg}}weight {{weight_kg}}{{/weight_kg}}{{^weight_kg}}weight: not yet "
      "computed{{/weight_kg}}\n"
      "{{#items}}\n"
      "- {{name}} = {{value}}\n"
      "{{/items}}\n";
  const json d = {
      {"robot", "beetle"},
      {"joints", 12},
      {"weight_kg", nullptr},
      {"items", json::array({{{"name", "a"}, {"value", 3.9}}, {{"name", "b"}, {"value", 0}}})}};
  const std::string out = renderTemplate(t, d);
  EXPECT_EQ(out,
            "# beetle\n"
            "joints: 12\n"
            "weight: not yet computed\n"
            "- a = 3.90\n"
            "- b = 0\n");
}

TEST(PdfTemplate, FloatsShowThreeSignificantDigitsIntegersInFull) {
  const json d = {{"a", 11.87},    {"b", 0.1},    {"c", 14152},
                  {"d", -1.96},    {"e", 1e-7},   {"f", 0.0014240974939359224},
                  {"g", 14152.25}, {"h", 1234567}};
  EXPECT_EQ(renderTemplate("{{a}} {{b}} {{c}} {{d}} {{e}} {{f}} {{g}} {{h}}", d),
            "11.9 0.100 14152 -1.96 1.00 × 10⁻⁷ 0.00142 14152 1234567");
}

TEST(PdfTemplate, KeysWithAUnitAlsoGiveTheQuantityWithItsUnit) {
  const json d = {{"volume_m3", 0.0014240974939359224},
                  {"angle_deg", 11.064922052856234},
                  {"thickness_m", 0.004},
                  {"gap_mm", 1.5},
                  {"modulus_pa", 5e5},
                  {"screws_kg", 0.0021},
                  {"density_kg_m3", 1100.0},
                  {"size_m", json::array({0.281, 1e-17, -0.114})},
                  {"torque_limit_nm", 1.96},
                  {"count", 3}};
  EXPECT_EQ(
      renderTemplate("{{volume}}|{{angle}}|{{thickness}}|{{gap}}|{{modulus}}|{{screws}}|"
                     "{{density}}|{{size}}|{{torque_limit}}|{{count}}",
                     d),
      "0.00142 m³|11.1°|4.00 mm|1.50 mm|500 kPa|2.10 g|1100 kg/m³|281, 0, -114 mm|1.96 N·m|3");
  // The key itself stays the bare number, for tables with the unit in the header.
  EXPECT_EQ(renderTemplate("{{volume_m3}} {{angle_deg}} {{screws_kg}}", d), "0.00142 11.1 0.00210");
}

TEST(PdfTemplate, DerivedQuantityNamesNeverHideDataOrGuess) {
  // An existing key wins; two keys giving one name give none; null, NaN, strings and
  // mixed arrays give none, so inverted sections still say what is missing.
  const json d = {{"mass_kg", 2.0},     {"mass", "given"},
                  {"weight_kg", 3.9},   {"weight_n", 38.3},
                  {"drift_m", nullptr}, {"noise_m", std::nan("")},
                  {"label_m", "text"},  {"mixed_m", json::array({0.1, "x"})}};
  EXPECT_EQ(renderTemplate("{{mass}}|{{weight}}|{{weight_kg}}|{{weight_n}}|"
                           "{{^drift}}no drift{{/drift}}|{{^noise}}no noise{{/noise}}|"
                           "{{^label}}no label{{/label}}|{{^mixed}}no mixed{{/mixed}}",
                           d),
            "given||3.90|38.3|no drift|no noise|no label|no mixed");
}

TEST(PdfTemplate, HasFlagsForArrays) {
  const std::string t =
      "{{#has_xs}}header\n{{#xs}}| {{.}} |\n{{/xs}}{{/has_xs}}{{^has_xs}}none{{/has_xs}}";
  EXPECT_EQ(renderTemplate(t, json{{"xs", json::array({"p", "q"})}}), "header\n| p |\n| q |\n");
  EXPECT_EQ(renderTemplate(t, json{{"xs", json::array()}}), "none");
  EXPECT_EQ(renderTemplate(t, json::object()), "none");
}

TEST(PdfTemplate, EscapingProtectsTheMarkupNotHtml) {
  // HTML characters pass unchanged; markup characters from data cannot break a table or
  // start a block.
  const json d = {
      {"a", "<b> & \"c\""}, {"cell", "x|y"}, {"head", "# not a heading"}, {"star", "2*3"}};
  const std::string out = renderTemplate("{{a}}\n| {{cell}} | z |\n{{head}}\n{{star}}", d);
  EXPECT_TRUE(has(out, "<b> & \"c\"")) << out;
  std::vector<MarkupLine> lines;
  for (const std::string& l :
       {std::string("| ") + escapeMarkup("x|y") + " | z |", escapeMarkup("# not a heading")})
    lines.push_back({l, 1});
  const Markup m = parseMarkup(lines, "t");
  ASSERT_EQ(m.blocks.size(), 2u);
  const auto* table = std::get_if<Table>(&m.blocks[0].content);
  ASSERT_NE(table, nullptr);
  ASSERT_EQ(table->header.size(), 2u);
  EXPECT_EQ(plainText(table->header[0]), "x|y");
  const auto* para = std::get_if<Paragraph>(&m.blocks[1].content);
  ASSERT_NE(para, nullptr);
  EXPECT_EQ(plainText(para->text), "# not a heading");
  EXPECT_EQ(plainText(escapeMarkup("2*3 **x**")), "2*3 **x**");
  for (const std::string v : {"Table: not a caption", "\\pagebreak", "- not a bullet", "[[plot:x]]",
                              "![a](b.png)", "::: cover", "`x` \\ y"}) {
    const Markup one = parseMarkup({{escapeMarkup(v), 1}}, "t");
    ASSERT_EQ(one.blocks.size(), 1u) << v;
    const auto* q = std::get_if<Paragraph>(&one.blocks[0].content);
    ASSERT_NE(q, nullptr) << v;
    EXPECT_EQ(plainText(q->text), v);
  }
  EXPECT_EQ(renderTemplate("{{{head}}}", d), "# not a heading");  // triple: raw markup
  EXPECT_EQ(escapeMarkup("two\n# lines"), "two\n\\# lines");
}

TEST(PdfTemplate, LinesKnowTheirTemplateLine) {
  const std::string t =
      "first\n"       // 1
      "{{#xs}}\n"     // 2 (standalone: removed)
      "item {{.}}\n"  // 3
      "{{/xs}}\n"     // 4
      "{{^ys}}\n"     // 5
      "no ys\n"       // 6
      "{{/ys}}\n"     // 7
      "last {{v}}";   // 8
  const std::vector<MarkupLine> lines =
      renderTemplateLines(t, json{{"xs", json::array({1, 2})}, {"v", "end"}}, "t");
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0].text, "first");
  EXPECT_EQ(lines[0].template_line, 1);
  EXPECT_EQ(lines[1].text, "item 1");
  EXPECT_EQ(lines[1].template_line, 3);
  EXPECT_EQ(lines[2].text, "item 2");
  EXPECT_EQ(lines[2].template_line, 3);
  EXPECT_EQ(lines[3].text, "no ys");
  EXPECT_EQ(lines[3].template_line, 6);
  EXPECT_EQ(lines[4].text, "last end");
  EXPECT_EQ(lines[4].template_line, 8);
}

TEST(PdfTemplate, BadTemplateNamesTheTemplateAndLine) {
  const std::string m =
      errorOf([] { renderTemplate("ok\nok\n{{#open}}\ntext\n", json::object(), "x.mustache"); });
  EXPECT_TRUE(has(m, "x.mustache")) << m;
  EXPECT_TRUE(has(m, "line 3")) << m;
  EXPECT_TRUE(has(m, "open")) << m;
  const std::string u =
      errorOf([] { renderTemplate("a\n{{/never}}\n", json::object(), "y.mustache"); });
  EXPECT_TRUE(has(u, "'y.mustache' line 2")) << u;
  EXPECT_TRUE(has(u, "never")) << u;
}

TEST(PdfTemplate, DesignReportSaysNotYetComputedAndNeverFakesNumbers) {
  const json d = {
      {"robot", "beetle"}, {"date", "2024-01-01"}, {"skinbot_version", "0.1.0"}, {"joints", 12}};
  const std::string out = renderTemplate(designTemplate(), d, "design_report.mustache");
  // The summary row: joints known, four cells missing.
  size_t row = out.find("| beetle |");
  ASSERT_NE(row, std::string::npos) << out;
  const std::string line = out.substr(row, out.find('\n', row) - row);
  EXPECT_TRUE(has(line, "| 12 |")) << line;
  size_t n = 0;
  for (size_t p = 0; (p = line.find("not yet computed", p)) != std::string::npos; p += 5) ++n;
  EXPECT_EQ(n, 4u) << line;
  EXPECT_TRUE(has(out, "No renders yet")) << out;
  EXPECT_TRUE(has(out, "No joint table yet")) << out;
  EXPECT_TRUE(has(out, "Every stage has run")) << out;
  EXPECT_FALSE(has(out, "[[plot:")) << out;
  // Full data: no placeholder left.
  const json full = {
      {"robot", "beetle"},
      {"date", "d"},
      {"joints", 12},
      {"skin_vertices", 14152},
      {"glue_vertices", 140},
      {"weight_kg", 3.9},
      {"frame_time_s", 3.2},
      {"views", json::array({{{"caption", "Front"}, {"path", "renders/front.png"}}})},
      {"joint_table", json::array({{{"name", "FL knee"},
                                    {"axis", "y"},
                                    {"lower_deg", -70},
                                    {"upper_deg", 70},
                                    {"motor", "MG995R"},
                                    {"torque_limit_nm", 1.96}}})},
      {"missing_stages", json::array({{{"stage", "video"}, {"sentence", "No MP4 yet."}}})}};
  const std::string o2 = renderTemplate(designTemplate(), full, "design_report.mustache");
  EXPECT_TRUE(has(o2, "| beetle | 12 | 14152 | 140 | 3.90 | 3.20 |\n")) << o2;
  EXPECT_TRUE(has(o2, "![Front](renders/front.png){width=0.32}")) << o2;
  EXPECT_TRUE(has(o2, "| FL knee | y | -70 | 70 | MG995R | 1.96 |")) << o2;
  EXPECT_TRUE(has(o2, "- **video**: No MP4 yet.")) << o2;
  // And it parses as markup.
  EXPECT_NO_THROW(parseMarkup(renderTemplateLines(designTemplate(), full, "d"), "d"));
}
