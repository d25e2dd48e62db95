// End-to-end: report_templates/design_report.mustache with fake, clearly labelled data.
// Set SKINBOT_PDF_DEMO_DIR to keep the sample report (PDF, its renders and plots) there.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "io/atomic_file.h"
#include "report/image.h"
#include "report/pdf/pdf_writer.h"
#include "report/plot/line_plot_png.h"
#include "support/pdf_tools.h"

namespace fs = std::filesystem;
using namespace skinbot;
using namespace skinbot::report;
using nlohmann::json;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// A shaded ellipse (centre cx, cy; semi-axes rx, ry) lit from the upper left.
void blob(Image& img, double cx, double cy, double rx, double ry, const double rgb[3]) {
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const double u = (x - cx) / rx, v = (y - cy) / ry, r2 = u * u + v * v;
      if (r2 > 1.0) continue;
      const double nz = std::sqrt(1.0 - r2);
      const double light = std::clamp(0.35 + 0.65 * (-0.45 * u - 0.55 * v + 0.7 * nz), 0.15, 1.0);
      std::uint8_t* p = img.at(x, y);
      for (int c = 0; c < 3; ++c)
        p[c] = static_cast<std::uint8_t>(std::clamp(rgb[c] * light, 0.0, 255.0));
    }
}

/// A leg as a chain of blobs from (x0, y0) to (x1, y1).
void leg(Image& img, double x0, double y0, double x1, double y1, double r, const double rgb[3]) {
  const int n = 24;
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    blob(img, x0 + t * (x1 - x0), y0 + t * (y1 - y0), r, r, rgb);
  }
}

/// Fake "render" of a beetle-like robot: placeholder art, not a skinbot render.
Image fakeRender(const std::string& view) {
  Image img(480, 360);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      std::uint8_t* p = img.at(x, y);
      const double t = static_cast<double>(y) / img.height;
      p[0] = static_cast<std::uint8_t>(236 - 30 * t);
      p[1] = static_cast<std::uint8_t>(240 - 26 * t);
      p[2] = static_cast<std::uint8_t>(246 - 18 * t);
    }
  const double skin[3] = {214, 160, 98}, dark[3] = {150, 105, 60}, shadow[3] = {170, 174, 180};
  if (view == "top") {
    for (int s : {-1, 1})
      for (double fx : {-95.0, 95.0})
        leg(img, 240 + fx, 180 + s * 40, 240 + fx * 1.25, 180 + s * 135, 17, dark);
    blob(img, 240, 180, 150, 78, skin);
    blob(img, 240 - 175, 180, 42, 38, skin);
  } else if (view == "side") {
    blob(img, 240, 318, 190, 16, shadow);
    for (double fx : {-110.0, 100.0}) {
      leg(img, 240 + fx, 185, 240 + fx + 18, 250, 18, dark);
      leg(img, 240 + fx + 18, 250, 240 + fx + 4, 305, 15, dark);
    }
    blob(img, 240, 170, 165, 62, skin);
    blob(img, 240 - 185, 150, 40, 36, skin);
  } else {
    blob(img, 240, 318, 170, 18, shadow);
    for (int s : {-1, 1}) {
      leg(img, 240 + s * 85, 180, 240 + s * 140, 240, 18, dark);
      leg(img, 240 + s * 140, 240, 240 + s * 135, 305, 15, dark);
    }
    blob(img, 240, 170, 120, 70, skin);
    blob(img, 240, 165, 50, 44, skin);
  }
  return img;
}

LinePlot fakeTorques() {
  LinePlot p;
  p.title = "Knee torques over one gait cycle (fake test data)";
  p.x_label = "time (s)";
  p.y_label = "torque (N·m)";
  const char* names[4] = {"front left knee", "front right knee", "hind left knee",
                          "hind right knee"};
  for (int leg_i = 0; leg_i < 4; ++leg_i) {
    Series s;
    s.name = names[leg_i];
    const double phase = leg_i * kPi / 2;
    for (int i = 0; i <= 500; ++i) {
      const double t = i * 0.005;
      s.x.push_back(t);
      s.y.push_back(1.25 * std::sin(2 * kPi * t / 2.5 + phase) +
                    0.35 * std::sin(4 * kPi * t / 2.5 + 2 * phase) +
                    0.2 * std::exp(-std::pow((t - 0.6 - 0.45 * leg_i) / 0.05, 2)));
    }
    p.series.push_back(s);
  }
  p.hlines = {{1.96, "+1.96 N·m motor limit", Rgb{200, 30, 30}, true},
              {-1.96, "−1.96 N·m motor limit", Rgb{200, 30, 30}, true}};
  return p;
}

LinePlot fakeCom() {
  LinePlot p;
  p.title = "Centre of mass height (fake test data)";
  p.x_label = "time (s)";
  p.y_label = "height (m)";
  Series plan, skin;
  plan.name = "kinematic plan";
  skin.name = "with skin deformation";
  skin.dashed = true;
  for (int i = 0; i <= 250; ++i) {
    const double t = i * 0.01;
    plan.x.push_back(t);
    plan.y.push_back(0.182 + 0.004 * std::sin(4 * kPi * t / 2.5));
    skin.x.push_back(t);
    skin.y.push_back(0.176 + 0.005 * std::sin(4 * kPi * t / 2.5 - 0.3));
  }
  p.series = {plan, skin};
  return p;
}

json fakeData() {
  json joints = json::array();
  const char* legs[4] = {"front left", "front right", "hind left", "hind right"};
  const char* parts[3] = {"shoulder", "knee", "ankle"};
  const int lo[3] = {-45, -70, -70}, hi[3] = {45, 70, 70};
  const char* axis[3] = {"x (roll)", "y (pitch)", "y (pitch)"};
  for (const char* l : legs)
    for (int k = 0; k < 3; ++k)
      joints.push_back({{"name", std::string(l) + " " + parts[k]},
                        {"axis", axis[k]},
                        {"lower_deg", lo[k]},
                        {"upper_deg", hi[k]},
                        {"motor", "MG995R"},
                        {"torque_limit_nm", 1.96}});
  return {
      {"robot", "beetle"},
      {"date", "generated by the skinbot test suite"},
      {"notice",
       "FAKE TEST DATA: every number, render and curve in this report is made up to test the "
       "layout."},
      {"run_dir", "runs/beetle-demo"},
      {"cover_image", "renders/side.png"},
      {"joints", 12},
      {"skin_vertices", 14152},
      {"glue_vertices", 140},
      {"weight_kg", 3.9},
      {"frame_time_s", nullptr},
      {"machine", "a 2-core CI machine"},
      {"views",
       json::array(
           {{{"caption", "Front view (fake placeholder art)"}, {"path", "renders/front.png"}},
            {{"caption", "Side view (fake placeholder art)"}, {"path", "renders/side.png"}},
            {{"caption", "Top view (fake placeholder art)"}, {"path", "renders/top.png"}}})},
      {"joint_table", joints},
      {"plots",
       json::array({{{"name", "torques"},
                     {"caption",
                      "Knee torques over one gait cycle with the ±1.96 N·m motor limits (fake test "
                      "data)."}},
                    {{"name", "com"},
                     {"caption", "Centre of mass height: plan and with skin (fake test data)."}}})},
      {"stage_times", json::array({{{"stage", "skeleton and skin design"}, {"seconds", 12.4}},
                                   {{"stage", "space-time optimization"}, {"seconds", 41.0}}})},
      {"missing_stages",
       json::array({{{"stage", "frame-by-frame optimization"},
                     {"sentence",
                      "The per-frame optimization time is not known, and the torques shown come "
                      "from the space-time plan only."}},
                    {{"stage", "video"}, {"sentence", "No MP4 of the walk has been rendered."}}})}};
}

}  // namespace

TEST(PdfDesignReport, RendersTheTemplateWithFakeData) {
  const char* keep = std::getenv("SKINBOT_PDF_DEMO_DIR");
  const fs::path dir =
      keep ? fs::path(keep)
           : fs::temp_directory_path() / ("skinbot_design_report_" + std::to_string(::getpid()));
  fs::create_directories(dir / "renders");
  for (const char* v : {"front", "side", "top"})
    writePng(dir / "renders" / (std::string(v) + ".png"), fakeRender(v));
  const std::map<std::string, LinePlot> plots = {{"torques", fakeTorques()}, {"com", fakeCom()}};
  writePng(dir / "torques.png", renderLinePlotPng(plots.at("torques"), 960, 540));
  const fs::path out = dir / "design_report.pdf";
  writeReportPdf(fs::path(SKINBOT_SOURCE_DIR) / "report_templates" / "design_report.mustache",
                 fakeData(), plots, dir, out);

  const fs::path txt = dir / "design_report.txt";
  ASSERT_EQ(
      std::system(
          ("pdftotext -layout '" + out.string() + "' '" + txt.string() + "' 2>/dev/null").c_str()),
      0);
  const std::string text = io::readFile(txt);
  EXPECT_NE(text.find("FAKE TEST DATA"), std::string::npos);
  EXPECT_NE(text.find("beetle design report"), std::string::npos);
  EXPECT_NE(text.find("14152"), std::string::npos);
  EXPECT_NE(text.find("not yet computed"), std::string::npos);  // frame_time_s is null
  EXPECT_NE(text.find("front left knee"), std::string::npos);
  EXPECT_NE(text.find("torque limit (N·m)"), std::string::npos);
  EXPECT_NE(text.find("Stages not yet run"), std::string::npos);
  EXPECT_NE(text.find("frame-by-frame optimization"), std::string::npos);
  EXPECT_NE(text.find("Figure 5."), std::string::npos);  // 3 views + 2 plots
  std::smatch m;
  const std::regex kOf(R"(page 2 of ([0-9]+))");
  ASSERT_TRUE(std::regex_search(text, m, kOf)) << text;
  EXPECT_GE(std::stoi(m[1].str()), 3);
  EXPECT_LT(fs::file_size(out), 600u * 1024) << "images or fonts bloat the PDF";
  test::expectCleanPdf(out);  // qpdf --check passes, poppler renders without a warning
  if (!keep) fs::remove_all(dir);
}
