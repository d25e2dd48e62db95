// The ToUnicode CMap of the report fonts: a valid bfrange CMap, and report PDFs that poppler
// opens without a warning, qpdf accepts and pdftotext reads back character for character.
#include "report/pdf/haru_to_unicode.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "report/format_quantity.h"
#include "report/pdf/pdf_writer.h"
#include "support/pdf_tools.h"

namespace fs = std::filesystem;
using namespace skinbot;
using namespace skinbot::report;

namespace {

/// Characters the reports print (templates, captions, units, formatted numbers) and a few
/// outside WinAnsi that text may hold: each must come back from pdftotext.
const std::vector<std::string> kSpecial = {
    "°", "·", "×", "±", "²", "³", "µ", "—", "“", "”", "é",                // WinAnsi
    "≤", "≥", "→", "−", "α", "β", "θ", "ω", "Δ", "⟂", "⁻", "⁷", "⁶", "∞"  // beyond it
};

class PdfToUnicode : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("skinbot_to_unicode_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

/// A report-like PDF: cover, numbered sections (bookmarks), a paragraph, a table with bold and
/// mono cells, a vector plot with labels and a legend, every special character in each.
fs::path writeReportLikePdf(const fs::path& dir) {
  std::string all;
  for (const auto& c : kSpecial) all += c + " ";
  const std::string tpl =
      "::: cover\n"
      "title: Unicode check · N·m\n"
      "subtitle: {{all}}\n"
      ":::\n"
      "\n"
      "## Units → figures\n"
      "\n"
      "The skin is {{thickness}} thick, the torque limit ±{{torque_limit}}, the volume "
      "{{volume}}, the angle {{angle}}; θ ≤ 90°, ω ≥ 0, Δx → 0, a ⟂ b, −1.96, "
      "“quoted” — Lamé. All: {{all}}\n"
      "\n"
      "Table: Figures with units (kg·m², m³, µm).\n"
      "| figure | value |\n"
      "|---|--:|\n"
      "| **inertia (kg·m²)** | {{inertia}} |\n"
      "| `tiny (m³)` | {{tiny}} |\n"
      "| all | {{all}} |\n"
      "\n"
      "### Curves ± α\n"
      "\n"
      "[[plot:curve|Torque α (N·m) against θ (°): {{all}}]]{width=0.6}\n";
  const fs::path t = dir / "unicode.mustache";
  io::writeFileAtomic(t, tpl);
  const nlohmann::json data = {{"all", all},
                               {"thickness_m", 0.004},
                               {"torque_limit_nm", 1.96},
                               {"volume_m3", 0.0014240974939359224},
                               {"angle_deg", 11.064922052856234},
                               {"inertia", formatQuantity(2.5e-9, "kg·m²")},
                               {"tiny", formatSignificant(1.5e-7)}};
  LinePlot p;
  p.title = "θ → τ";
  p.x_label = "θ (°)";
  p.y_label = "τ (N·m) ≤ ±1.96";
  Series s;
  s.name = "knee α ≥ 0";
  for (int i = 0; i <= 20; ++i) {
    s.x.push_back(9.0 * i);
    s.y.push_back(1.5 * std::sin(0.05 * i));
  }
  p.series.push_back(s);
  p.hlines = {{1.96, "+1.96 N·m ⟂", Rgb{200, 30, 30}, true}};
  const fs::path out = dir / "unicode.pdf";
  writeReportPdf(t, data, {{"curve", p}}, dir, out);
  return out;
}

}  // namespace

TEST(PdfToUnicodeCMap, IsABfrangeIdentityOverTheBasicPlaneWithoutSurrogates) {
  const std::string cmap = identityUcs2ToUnicodeCMap();
  EXPECT_EQ(cmap.find("cidrange"), std::string::npos) << "ToUnicode allows bfchar/bfrange only";
  EXPECT_NE(cmap.find("/CMapType 2 def"), std::string::npos);
  EXPECT_NE(cmap.find("1 begincodespacerange\n<0000> <FFFF>\nendcodespacerange"),
            std::string::npos);
  // Every block declares its count, at most 100 entries each (PDF 32000-1, 9.10.3).
  const std::regex kBlock(
      R"((\d+) beginbfrange\n((?:<[0-9A-F]{4}> <[0-9A-F]{4}> <[0-9A-F]{4}>\n)*)endbfrange)");
  const std::regex kEntry(R"(<([0-9A-F]{4})> <([0-9A-F]{4})> <([0-9A-F]{4})>)");
  std::set<int> high_bytes;
  int blocks = 0;
  for (std::sregex_iterator b(cmap.begin(), cmap.end(), kBlock), end; b != end; ++b) {
    ++blocks;
    const std::string body = (*b)[2].str();
    int entries = 0;
    for (std::sregex_iterator e(body.begin(), body.end(), kEntry); e != end; ++e) {
      ++entries;
      const int lo = std::stoi((*e)[1].str(), nullptr, 16);
      const int hi = std::stoi((*e)[2].str(), nullptr, 16);
      const int dst = std::stoi((*e)[3].str(), nullptr, 16);
      EXPECT_EQ(lo & 0xFF, 0x00);
      EXPECT_EQ(hi, lo | 0xFF) << "a range stays within one high byte";
      EXPECT_EQ(dst, lo) << "identity: code = UTF-16 unit";
      EXPECT_TRUE(high_bytes.insert(lo >> 8).second) << "high byte mapped twice";
    }
    EXPECT_EQ(entries, std::stoi((*b)[1].str()));
    EXPECT_LE(entries, 100);
  }
  EXPECT_EQ(blocks, 3);
  EXPECT_EQ(high_bytes.size(), 256u - 8u);
  for (int h = 0xD8; h <= 0xDF; ++h) EXPECT_EQ(high_bytes.count(h), 0u) << "surrogate " << h;
}

TEST_F(PdfToUnicode, ReportPdfOpensCleanlyAndItsTextReadsBack) {
  const fs::path pdf = writeReportLikePdf(dir_);
  test::expectCleanPdf(pdf);
  const std::string text = test::pdfText(pdf);
  for (const auto& c : kSpecial) EXPECT_NE(text.find(c), std::string::npos) << c << "\n" << text;
  for (const char* s : {"4.00 mm", "±1.96 N·m", "0.00142 m³", "11.1°", "2.50 × 10⁻⁹ kg·m²",
                        "1.50 × 10⁻⁷", "θ ≤ 90°", "a ⟂ b", "−1.96", "“quoted” — Lamé",
                        "Units → figures", "θ (°)", "knee α ≥ 0", "+1.96 N·m ⟂"})
    EXPECT_NE(text.find(s), std::string::npos) << s << "\n" << text;
  // libharu's own CMap (begincidrange) is gone from every font (regular, bold, mono): each
  // has the three bfrange blocks.
  const fs::path qdf = dir_ / "unicode_qdf.pdf";
  const test::ToolResult q =
      test::runTool(test::requireTool("qpdf", "qpdf"),
                    "--qdf --object-streams=disable '" + pdf.string() + "' '" + qdf.string() + "'");
  ASSERT_EQ(q.code, 0) << q.err;
  const std::string raw = io::readFile(qdf);
  EXPECT_EQ(raw.find("begincidrange"), std::string::npos);
  size_t blocks = 0;
  for (size_t at = 0; (at = raw.find("beginbfrange", at)) != std::string::npos; ++at) ++blocks;
  EXPECT_EQ(blocks, 9u) << "three fonts with three bfrange blocks each";
}
