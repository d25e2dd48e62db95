// A representative report scene (skinned quadruped-like robot): renders every element kind at
// 720p with a ~100k-triangle skin, checks that each shows up, and reports the frame time.
// Set SKINBOT_RENDER_DEMO_PNG=/path.png to also write the image for a visual check.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>

#include "render_test_util.h"
#include "report/image.h"
#include "report/render/renderer.h"

namespace skinbot::report::render {
namespace {

using testing::colorDistance;

/// CPU time of the whole process (all llvmpipe threads), s.
double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// Ellipsoidal "skin" around the body with a smooth pseudo-stress field (kPa).
SceneMesh skinMesh() {
  SceneMesh m;
  auto sphere = testing::sphereMesh(Vec3::Zero(), 1.0, 224, 224, 0.02);
  for (int i = 0; i < sphere->numVertices(); ++i) {
    const Vec3 p = sphere->V.row(i);
    sphere->V.row(i) << 0.24 * p.x(), 0.12 * p.y(), 0.075 * p.z() + 0.30;
  }
  m.mesh = sphere;
  m.vertex_scalar.resize(sphere->numVertices());
  for (int i = 0; i < sphere->numVertices(); ++i) {
    const Vec3 p = sphere->V.row(i);
    m.vertex_scalar[i] = 20.0 + 15.0 * std::sin(9.0 * p.x()) * std::cos(14.0 * p.y()) +
                         40.0 * std::max(0.0, 0.30 - p.z());
  }
  m.scalar_min = 0.0;
  m.scalar_max = 60.0;
  m.color_map = ColorMap::kViridis;
  return m;
}

Scene demoScene() {
  Scene s;
  s.ground.half_size_m = 1.6;
  s.meshes.push_back(skinMesh());
  // Legs: hip at the body corners, knee forward, foot on the ground.
  const double hx[] = {0.17, 0.17, -0.17, -0.17}, hy[] = {0.09, -0.09, 0.09, -0.09};
  MatX3 feet(4, 3);
  for (int k = 0; k < 4; ++k) {
    const Vec3 hip(hx[k], hy[k], 0.28), knee(hx[k] + 0.05, hy[k] * 1.15, 0.15),
        foot(hx[k] + 0.01, hy[k] * 1.2, 0.018);
    s.links.push_back({hip, knee, 0.016});
    s.links.push_back({knee, foot, 0.013});
    s.joints.push_back({hip, 0.024});
    s.joints.push_back({knee, 0.021});
    s.points.push_back({foot, 0.018, Vec3(0.25, 0.27, 0.30)});
    feet.row(k) = foot.transpose();
    // Ground reaction forces (N), 4 mm per newton.
    s.arrows.push_back(
        {Vec3(foot.x(), foot.y(), 0.0), Vec3(6.0 - 3.0 * k, -2.0, 45.0 + 8.0 * k), 0.004, 0.006});
  }
  // Support polygon of the stance feet (order around the hull: FL, FR, HR, HL).
  FilledPolygon support;
  support.points_W.resize(4, 3);
  support.points_W << feet(0, 0), feet(0, 1), 0.0, feet(2, 0), feet(2, 1), 0.0, feet(3, 0),
      feet(3, 1), 0.0, feet(1, 0), feet(1, 1), 0.0;
  support.outline_radius_m = 0.0035;
  s.polygons.push_back(support);
  // Base trajectory ahead (+x) and its past in a lighter colour.
  Polyline ahead, past;
  ahead.points_W.resize(36, 3);
  past.points_W.resize(26, 3);
  for (int i = 0; i < 36; ++i)
    ahead.points_W.row(i) << 0.02 * i, 0.06 * std::sin(0.12 * i), 0.40 + 0.01 * std::sin(0.5 * i);
  for (int i = 0; i < 26; ++i)
    past.points_W.row(i) << -0.5 + 0.02 * i, 0.06 * std::sin(0.12 * (i - 25)), 0.40;
  past.color = Vec3(0.55, 0.70, 0.88);
  s.polylines = {past, ahead};
  // Centre-of-mass marker.
  s.points.push_back({Vec3(0.0, 0.0, 0.30), 0.02, Vec3(0.95, 0.80, 0.25), 1.0});
  s.color_bar.enabled = true;
  return s;
}

TEST(RenderDemo, RepresentativeSceneShowsEveryElement) {
  const Scene scene = demoScene();
  ASSERT_GT(scene.meshes[0].mesh->numFaces(), 95000);
  Renderer renderer;  // defaults: 1280x720, 4x MSAA, shadows
  Box3 bounds = sceneBounds(scene);
  const Camera cam = cameraPreset(CameraPreset::kPerspective, bounds, 1280.0 / 720.0);
  const Image img = renderer.render(scene, cam);
  const double cpu0 = cpuSeconds();
  const Image again = renderer.render(scene, cam);  // geometry cached
  const double cpu = cpuSeconds() - cpu0;
  const RenderStats stats = renderer.lastStats();
  EXPECT_TRUE(img.rgb == again.rgb);
  std::printf("[ demo ] %s | %s | %lld triangles | second frame %.3f s wall, %.3f s CPU\n",
              renderer.glRenderer().c_str(), renderer.glVersion().c_str(),
              static_cast<long long>(stats.triangles), stats.seconds, cpu);
  if (const char* path = std::getenv("SKINBOT_RENDER_DEMO_PNG")) writePng(path, img);

  // Pixel of a world point, clamped into the image (the EXPECT flags points outside it).
  const auto px = [&](const Vec3& p) {
    const Vec2 q = projectToPixel(cam, img.width, img.height, p).pixel;
    EXPECT_TRUE(q.x() >= 0 && q.x() < img.width && q.y() >= 0 && q.y() < img.height)
        << "point " << p.transpose() << " projects outside the image";
    return std::pair{std::clamp(static_cast<int>(q.x()), 0, img.width - 1),
                     std::clamp(static_cast<int>(q.y()), 0, img.height - 1)};
  };
  const Vec3 bg = renderer.options().background;
  // The skin is colour-mapped: its top centre is neither background nor grey.
  auto [sx, sy] = px(Vec3(0.0, 0.0, 0.375));
  EXPECT_GT(colorDistance(img, sx, sy, bg), 40);
  // An arrow shaft is red-dominant.
  const Arrow& a = scene.arrows[1];
  auto [ax, ay] = px(a.start_W + 0.85 * a.scale * a.vector);
  EXPECT_GT(testing::checkedAt(img, ax, ay)[0], testing::checkedAt(img, ax, ay)[2] + 40);
  // The ground grid is drawn: along a row of the ground in front of the robot the brightness
  // varies (grid lines), unlike the flat background.
  auto [gx, gy] = px(Vec3(0.45, -0.3, 0.0));
  int lo = 255, hi = 0;
  for (int x = std::max(gx - 60, 0); x <= std::min(gx + 60, img.width - 1); ++x) {
    lo = std::min<int>(lo, testing::checkedAt(img, x, gy)[1]);
    hi = std::max<int>(hi, testing::checkedAt(img, x, gy)[1]);
  }
  EXPECT_GT(hi - lo, 20) << "row " << gy << " around x " << gx;
  // Colour bar present at its legend rectangle.
  const auto legend = colorBarLegend(scene, img.width, img.height);
  ASSERT_TRUE(legend.has_value());
  EXPECT_LE(colorDistance(img, (legend->x0 + legend->x1) / 2, legend->y1 - 1,
                          colorMapRgb(ColorMap::kViridis, 0.0)),
            3);
}

}  // namespace
}  // namespace skinbot::report::render
