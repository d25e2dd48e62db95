#include "report/pdf/pdf_writer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "core/error.h"
#include "io/atomic_file.h"
#include "report/image.h"

namespace fs = std::filesystem;
using namespace skinbot;
using namespace skinbot::report;
using nlohmann::json;

namespace {

class PdfWriter : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("skinbot_pdf_writer_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "renders");
    Image img(64, 48);
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 64; ++x) {
        std::uint8_t* p = img.at(x, y);
        p[0] = static_cast<std::uint8_t>(x * 4);
        p[1] = static_cast<std::uint8_t>(y * 5);
        p[2] = 128;
      }
    writePng(dir_ / "renders" / "front.png", img);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path writeTemplate(const std::string& text, const std::string& name = "t.mustache") {
    const fs::path p = dir_ / name;
    io::writeFileAtomic(p, text);
    return p;
  }

  /// Text of the PDF (pdftotext -layout); fails the test when pdftotext fails.
  std::string pdfText(const fs::path& pdf) {
    const fs::path txt = dir_ / "out.txt";
    const std::string cmd =
        "pdftotext -layout '" + pdf.string() + "' '" + txt.string() + "' 2>/dev/null";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    return fs::exists(txt) ? io::readFile(txt) : std::string();
  }

  std::string pdfInfo(const fs::path& pdf) {
    const fs::path txt = dir_ / "info.txt";
    const std::string cmd = "pdfinfo '" + pdf.string() + "' > '" + txt.string() + "' 2>/dev/null";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    return fs::exists(txt) ? io::readFile(txt) : std::string();
  }

  int pdfPages(const fs::path& pdf) {
    std::smatch m;
    const std::string info = pdfInfo(pdf);
    static const std::regex kPages(R"(Pages:\s+([0-9]+))");
    return std::regex_search(info, m, kPages) ? std::stoi(m[1].str()) : -1;
  }

  /// Files in dir_ whose name contains ".tmp-".
  int temporaries() const {
    int n = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir_))
      if (e.path().filename().string().find(".tmp-") != std::string::npos) ++n;
    return n;
  }

  static LinePlot torquePlot() {
    LinePlot p;
    p.title = "Torque";
    p.x_label = "time (s)";
    p.y_label = "torque (N·m)";
    Series s;
    s.name = "knee";
    for (int i = 0; i <= 100; ++i) {
      s.x.push_back(i * 0.02);
      s.y.push_back(1.2 * std::sin(i * 0.1));
    }
    p.series.push_back(s);
    p.hlines = {{1.96, "limit", Rgb{200, 0, 0}, true}, {-1.96, "", Rgb{200, 0, 0}, true}};
    return p;
  }

  template <class F>
  static std::string errorOf(F&& f) {
    try {
      f();
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
};

const char* kTwoPageTemplate =
    "# {{title}}\n"
    "\n"
    "## Motors\n"
    "\n"
    "Table: Servo limits\n"
    "| joint | torque limit (N·m) | range (°) |\n"
    "|---|---|---|\n"
    "{{#joints}}\n"
    "| {{name}} | {{limit}} | ±{{range}} |\n"
    "{{/joints}}\n"
    "\n"
    "![Front view](renders/front.png){width=0.4}\n"
    "\n"
    "\\pagebreak\n"
    "## Curves\n"
    "\n"
    "[[plot:torque|Knee torque with µ-scale ² labels]]\n";

json twoPageData() {
  json joints = json::array();
  for (int i = 0; i < 4; ++i)
    joints.push_back(
        {{"name", "leg" + std::to_string(i) + " knee"}, {"limit", 1.96}, {"range", 70}});
  return {{"title", "Beetle test report · N·m"}, {"joints", joints}};
}

}  // namespace

TEST_F(PdfWriter, ProducesAPdfWithTablesUtf8AndPageNumbers) {
  const fs::path out = dir_ / "report.pdf";
  writeReportPdf(writeTemplate(kTwoPageTemplate), twoPageData(), {{"torque", torquePlot()}}, dir_,
                 out);
  ASSERT_TRUE(fs::exists(out));
  EXPECT_EQ(pdfPages(out), 2);
  const std::string text = pdfText(out);
  EXPECT_NE(text.find("leg2 knee"), std::string::npos) << text;
  EXPECT_NE(text.find("torque limit (N·m)"), std::string::npos) << text;
  EXPECT_NE(text.find("±70"), std::string::npos) << text;
  EXPECT_NE(text.find("range (°)"), std::string::npos) << text;
  EXPECT_NE(text.find("page 1 of 2"), std::string::npos) << text;
  EXPECT_NE(text.find("page 2 of 2"), std::string::npos) << text;
  EXPECT_NE(text.find("Table 1."), std::string::npos) << text;
  EXPECT_NE(text.find("Figure 1."), std::string::npos) << text;
  EXPECT_NE(text.find("Figure 2."), std::string::npos) << text;
  EXPECT_NE(text.find("µ-scale ²"), std::string::npos) << text;
  EXPECT_NE(text.find("1 Motors"), std::string::npos) << text;            // numbered section
  EXPECT_NE(text.find("Beetle test report"), std::string::npos) << text;  // header
  // Plot text is vector text in the PDF.
  EXPECT_NE(text.find("time (s)"), std::string::npos) << text;
  EXPECT_EQ(temporaries(), 0);
  EXPECT_NE(pdfInfo(out).find("Title:           Beetle test report · N·m"), std::string::npos)
      << pdfInfo(out);
  // Bookmarks for the two sections.
  const fs::path outline = dir_ / "outline.txt";
  ASSERT_EQ(std::system(("pdftohtml -stdout -i -xml '" + out.string() + "' > '" + outline.string() +
                         "' 2>/dev/null")
                            .c_str()),
            0);
  const std::string xml = io::readFile(outline);
  EXPECT_TRUE(std::regex_search(xml, std::regex(R"(<item page="1">1[^<]*Motors</item>)"))) << xml;
  EXPECT_TRUE(std::regex_search(xml, std::regex(R"(<item page="2">2[^<]*Curves</item>)"))) << xml;
}

TEST_F(PdfWriter, OutputIsDeterministic) {
  const fs::path a = dir_ / "a.pdf", b = dir_ / "b.pdf";
  const fs::path t = writeTemplate(kTwoPageTemplate);
  writeReportPdf(t, twoPageData(), {{"torque", torquePlot()}}, dir_, a);
  writeReportPdf(t, twoPageData(), {{"torque", torquePlot()}}, dir_, b);
  EXPECT_EQ(io::readFile(a), io::readFile(b));
}

TEST_F(PdfWriter, LongTablesBreakPagesAndRepeatTheHeader) {
  json rows = json::array();
  for (int i = 0; i < 120; ++i)
    rows.push_back({{"name", "row" + std::to_string(i)}, {"limit", i}, {"range", i}});
  const fs::path out = dir_ / "long.pdf";
  writeReportPdf(writeTemplate(kTwoPageTemplate), json{{"title", "Long"}, {"joints", rows}},
                 {{"torque", torquePlot()}}, dir_, out);
  const int pages = pdfPages(out);
  EXPECT_GE(pages, 4);
  const std::string text = pdfText(out);
  size_t headers = 0;
  for (size_t p = 0; (p = text.find("torque limit (N·m)", p)) != std::string::npos; ++p) ++headers;
  EXPECT_GE(headers, 3u) << "table header not repeated after page breaks";
  EXPECT_NE(text.find("row119"), std::string::npos);
  EXPECT_NE(text.find("page " + std::to_string(pages) + " of " + std::to_string(pages)),
            std::string::npos);
}

TEST_F(PdfWriter, MissingImageNamesTheFileAndTemplateLine) {
  const fs::path out = dir_ / "x.pdf";
  const std::string t = "# T\n\nintro\n\n{{#views}}\n![{{caption}}]({{path}})\n{{/views}}\n";
  const json d = {{"views", json::array({{{"caption", "Side"}, {"path", "renders/side.png"}}})}};
  const std::string m = errorOf([&] { writeReportPdf(writeTemplate(t), d, {}, dir_, out); });
  EXPECT_NE(m.find("renders/side.png"), std::string::npos) << m;
  EXPECT_NE(m.find("t.mustache' line 6"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(temporaries(), 0);
}

TEST_F(PdfWriter, UnknownPlotNamesThePlotAndWhatExists) {
  const fs::path out = dir_ / "x.pdf";
  const std::string m = errorOf([&] {
    writeReportPdf(writeTemplate("text\n\n[[plot:tourqe]]\n"), json::object(),
                   {{"torque", torquePlot()}}, dir_, out);
  });
  EXPECT_NE(m.find("unknown plot 'tourqe'"), std::string::npos) << m;
  EXPECT_NE(m.find("available: torque"), std::string::npos) << m;
  EXPECT_NE(m.find("line 3"), std::string::npos) << m;
  LinePlot bad = torquePlot();
  bad.series[0].y[3] = NAN;
  const std::string n = errorOf([&] {
    writeReportPdf(writeTemplate("[[plot:torque]]\n"), json::object(), {{"torque", bad}}, dir_,
                   out);
  });
  EXPECT_NE(n.find("knee"), std::string::npos) << n;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(PdfWriter, BadOrMissingTemplateIsAnError) {
  const fs::path out = dir_ / "x.pdf";
  std::string m =
      errorOf([&] { writeReportPdf(dir_ / "nope.mustache", json::object(), {}, dir_, out); });
  EXPECT_NE(m.find("nope.mustache"), std::string::npos) << m;
  m = errorOf(
      [&] { writeReportPdf(writeTemplate("a\n{{#x}}\nb\n"), json::object(), {}, dir_, out); });
  EXPECT_NE(m.find("t.mustache' line 2"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(PdfWriter, WritesAtomicallyAndReportsLibharuErrors) {
  const fs::path out = dir_ / "keep.pdf";
  const fs::path t = writeTemplate("# Keep\n\nfirst version\n");
  writeReportPdf(t, json::object(), {}, dir_, out);
  const std::string before = io::readFile(out);
  // A failed render (missing image) leaves the old file untouched and no temporary.
  EXPECT_THROW(writeReportPdf(writeTemplate("![x](missing.png)\n", "bad.mustache"), json::object(),
                              {}, dir_, out),
               Error);
  EXPECT_EQ(io::readFile(out), before);
  EXPECT_EQ(temporaries(), 0);
  // A failure inside libharu's save: the temporary path is taken by a directory, so
  // HPDF_SaveToFile cannot open it. The error carries libharu's code.
  fs::create_directories(io::tempSibling(out));
  const std::string m = errorOf([&] { writeReportPdf(t, json::object(), {}, dir_, out); });
  EXPECT_NE(m.find("libharu error 0x"), std::string::npos) << m;
  EXPECT_NE(m.find("keep.pdf"), std::string::npos) << m;
  EXPECT_EQ(io::readFile(out), before);
  EXPECT_EQ(temporaries(), 0);
}

TEST_F(PdfWriter, ImagesAreEmbeddedAsRgbWithoutAlpha) {
  // 8-bit RGB with no soft mask (alpha makes PDFs about 10x larger).
  const fs::path out = dir_ / "img.pdf";
  writeReportPdf(writeTemplate("![Front](renders/front.png){width=1}\n"), json::object(), {}, dir_,
                 out);
  const fs::path txt = dir_ / "images.txt";
  ASSERT_EQ(
      std::system(
          ("pdfimages -list '" + out.string() + "' > '" + txt.string() + "' 2>/dev/null").c_str()),
      0);
  const std::string list = io::readFile(txt);
  EXPECT_NE(list.find("rgb"), std::string::npos) << list;
  EXPECT_EQ(list.find("smask"), std::string::npos) << list;
}
