// colorBarTicks (SI prefix, 1-2-5 ticks inside the range), captions, and the labels drawn next
// to a colour bar strip: ink left of and above the strip, nothing inside it.
#include "report/render/color_bar_labels.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "report/render/render_test_util.h"
#include "report/render/renderer.h"
#include "report/video/panel_label.h"
#include "support/golden.h"

using namespace skinbot;
using namespace skinbot::report;
using namespace skinbot::report::render;

namespace {

// Dark pixels (luma < 128) in the rectangle [x0, x1) x [y0, y1) of an image that was white.
int inkIn(const Image& img, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = std::max(y0, 0); y < std::min(y1, img.height); ++y)
    for (int x = std::max(x0, 0); x < std::min(x1, img.width); ++x) {
      const std::uint8_t* p = img.at(x, y);
      n += 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2] < 128;
    }
  return n;
}

ColorBarLegend legend(int w, int h, double max_pa) {
  Scene s;
  s.color_bar.enabled = true;
  s.color_bar.min = 0;
  s.color_bar.max = max_pa;
  s.color_bar.quantity = "skin von Mises stress";
  s.color_bar.unit = "Pa";
  return *colorBarLegend(s, w, h);
}

}  // namespace

TEST(ColorBarLabels, TicksTakeOnePrefixForTheRange) {
  const ColorBarTicks t = colorBarTicks(0, 137300, "Pa");
  EXPECT_EQ(t.display_unit, "kPa");
  EXPECT_DOUBLE_EQ(t.display_factor, 1e3);
  ASSERT_GE(t.values.size(), 3u);
  EXPECT_EQ(t.labels.front(), "0");
  EXPECT_EQ(t.labels.back(), "120");  // the last 1-2-5 tick inside [0, 137.3] kPa
  EXPECT_DOUBLE_EQ(t.values.back(), 120000);
  for (size_t i = 1; i < t.values.size(); ++i) EXPECT_GT(t.values[i], t.values[i - 1]);

  const ColorBarTicks mpa = colorBarTicks(0, 2.4e6, "Pa", 4);
  EXPECT_EQ(mpa.display_unit, "MPa");
  EXPECT_LE(mpa.values.size(), 4u);
  EXPECT_EQ(mpa.labels.back(), "2");  // step 1 MPa: 0, 1, 2 (step 0.5 would give 5 ticks)

  const ColorBarTicks plain = colorBarTicks(-1, 1, "");
  EXPECT_EQ(plain.display_unit, "");
  EXPECT_EQ(plain.labels.front(), "-1.0");
  const ColorBarTicks deg = colorBarTicks(0, 70, "°");
  EXPECT_EQ(deg.display_unit, "°");
  EXPECT_DOUBLE_EQ(deg.display_factor, 1.0);
  EXPECT_THROW(colorBarTicks(1, 0, "Pa"), Error);
  EXPECT_THROW(colorBarTicks(0, 1, "Pa", 1), Error);
}

TEST(ColorBarLabels, Captions) {
  EXPECT_EQ(colorBarCaption("stress", "kPa"), "stress (kPa)");
  EXPECT_EQ(colorBarCaption("stress", ""), "stress");
  EXPECT_EQ(colorBarCaption("", "kPa"), "(kPa)");
  EXPECT_EQ(colorBarCaption("", ""), "");
}

TEST(ColorBarLabels, NumbersLeftOfTheStripCaptionAboveNothingInside) {
  for (const auto& [w, h] : {std::pair{1280, 720}, std::pair{320, 240}}) {
    Image img(w, h, 255);
    const ColorBarLegend l = legend(w, h, 137300);
    drawColorBarLabels(&img, l);
    const int bar_h = l.y1 - l.y0;
    EXPECT_EQ(inkIn(img, l.x0, l.y0, l.x1, l.y1), 0) << w << ": the strip itself stays clear";
    // Each tick label sits left of the strip at its height: the bottom one ("0") and the top
    // one ("120" at 120/137.3 of the height).
    const int th = static_cast<int>(colorBarTextHeight(h));
    EXPECT_GT(inkIn(img, l.x0 - 8 * th, l.y1 - 2 * th, l.x0, l.y1 + th), 0) << w;
    const int y120 = l.y1 - static_cast<int>(120.0 / 137.3 * bar_h);
    EXPECT_GT(inkIn(img, l.x0 - 8 * th, y120 - th, l.x0, y120 + th), 0) << w;
    // Between ticks (half a step above "0") there is no ink left of the strip.
    const int y_gap = l.y1 - static_cast<int>(10.0 / 137.3 * bar_h);
    EXPECT_EQ(inkIn(img, l.x0 - 8 * th, y_gap - 2, l.x0, y_gap + 2), 0) << w;
    // The caption is above the strip.
    EXPECT_GT(inkIn(img, 0, 0, w, l.y0), 20) << w;
  }
  // Without a quantity and unit only the numbers are drawn: nothing above the strip.
  Image img(640, 480, 255);
  ColorBarLegend l = legend(640, 480, 1.0);
  l.quantity.clear();
  l.unit.clear();
  drawColorBarLabels(&img, l);
  const int th = static_cast<int>(colorBarTextHeight(480));
  EXPECT_EQ(inkIn(img, 0, 0, 640, l.y0 - th), 0);
  EXPECT_GT(inkIn(img, 0, l.y0, l.x0, l.y1 + 20), 0);
}

TEST(ColorBarLabels, StressRenderWithLabelledBarAndPanelTitleMatchesGolden) {
  // A stress-coloured plate (0 to 150 kPa across it) under a sphere, as the simulation video
  // draws a frame: colour bar with numbers, unit and quantity, panel title and time.
  Scene scene;
  SceneMesh plate;
  plate.mesh = skinbot::report::render::testing::gridMesh(24, -0.3, 0.3, -0.2, 0.2, 0.05);
  plate.vertex_scalar.resize(plate.mesh->numVertices());
  for (int i = 0; i < plate.mesh->numVertices(); ++i)
    plate.vertex_scalar[i] = 150e3 * (plate.mesh->V(i, 0) + 0.3) / 0.6;
  plate.scalar_min = 0;
  plate.scalar_max = 137.3e3;
  plate.color_map = ColorMap::kInferno;
  scene.meshes.push_back(plate);
  scene.joints.push_back({Vec3(0.0, 0.0, 0.12), 0.05});
  scene.color_bar.enabled = true;
  scene.color_bar.quantity = "skin von Mises stress";
  scene.color_bar.unit = "Pa";
  RenderOptions ro;
  ro.width = 480;
  ro.height = 270;
  Renderer renderer(ro);
  Image img = renderer.render(
      scene, cameraPreset(CameraPreset::kPerspective, sceneBounds(scene), 480.0 / 270.0));
  video::labelPanel(&img, "Beetle: simulation, skin stress", 1.25);
  test::expectMatchesGolden(img, "report/colour_bar_stress_panel", {},
                            renderer.glRenderer() + " / " + renderer.glVersion());
}
