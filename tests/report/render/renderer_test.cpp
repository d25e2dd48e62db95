// Off-screen renderer: determinism, projection, blending, colour maps, caching.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "core/error.h"
#include "render_test_util.h"
#include "report/render/renderer.h"

namespace skinbot::report::render {
namespace {

using testing::colorDistance;
using testing::gridMesh;
using testing::sphereMesh;

RenderOptions smallOptions(int w = 320, int h = 240) {
  RenderOptions o;
  o.width = w;
  o.height = h;
  return o;
}

/// A scene using every kind of element (opaque and translucent).
Scene everythingScene() {
  Scene s;
  SceneMesh body;
  body.mesh = sphereMesh(Vec3(0, 0, 0.25), 0.15, 48, 24, 0.05);
  body.vertex_scalar = body.mesh->V.col(2);
  body.scalar_min = 0.1;
  body.scalar_max = 0.4;
  s.meshes.push_back(body);
  SceneMesh shell;
  shell.mesh = sphereMesh(Vec3(0.25, 0.1, 0.2), 0.12, 32, 16);
  shell.opacity = 0.4;
  s.meshes.push_back(shell);
  s.links.push_back({Vec3(-0.2, 0, 0.05), Vec3(-0.2, 0, 0.3), 0.02});
  s.joints.push_back({Vec3(-0.2, 0, 0.3), 0.03});
  s.points.push_back({Vec3(0.1, -0.2, 0.0), 0.015, Vec3(0.2, 0.6, 0.9), 0.6});
  Polyline traj;
  traj.points_W.resize(20, 3);
  for (int i = 0; i < 20; ++i)
    traj.points_W.row(i) << -0.3 + 0.03 * i, -0.1, 0.02 + 0.1 * std::sin(0.3 * i);
  s.polylines.push_back(traj);
  FilledPolygon poly;
  poly.points_W.resize(4, 3);
  poly.points_W << -0.3, -0.3, 0, 0.3, -0.3, 0, 0.3, 0.3, 0, -0.3, 0.3, 0;
  poly.outline_radius_m = 0.004;
  s.polygons.push_back(poly);
  s.arrows.push_back({Vec3(0, 0, 0.4), Vec3(0, 0, 50.0), 0.002});
  s.color_bar.enabled = true;
  return s;
}

TEST(RenderRenderer, SameSceneGivesIdenticalPixelsAlsoInANewRenderer) {
  const Scene scene = everythingScene();
  const Camera cam = cameraPreset(CameraPreset::kPerspective, sceneBounds(scene), 320.0 / 240.0);
  Image a, b, c;
  {
    Renderer r(smallOptions());
    a = r.render(scene, cam);
    b = r.render(scene, cam);
  }
  {
    Renderer r(smallOptions());
    c = r.render(scene, cam);
  }
  ASSERT_EQ(a.width, 320);
  ASSERT_EQ(a.height, 240);
  EXPECT_TRUE(a.rgb == b.rgb);
  EXPECT_TRUE(a.rgb == c.rgb);
  // Not a blank frame: many pixels differ from the background.
  int non_bg = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      if (colorDistance(a, x, y, RenderOptions{}.background) > 10) ++non_bg;
  EXPECT_GT(non_bg, a.width * a.height / 10);
}

TEST(RenderRenderer, SphereAppearsWhereTheProjectionSays) {
  for (const auto& [ortho, msaa] : {std::pair{false, 4}, {true, 4}, {false, 0}}) {
    Scene scene;
    scene.ground.enabled = false;
    const Vec3 c(0.3, 0.15, 0.2);
    const double r = 0.12;
    scene.points.push_back({c, r, Vec3(0.9, 0.1, 0.1)});
    Camera cam;
    cam.eye_W = Vec3(2.5, -1.5, 1.0);
    cam.target_W = Vec3(0, 0, 0.1);  // sphere off the image centre
    cam.orthographic = ortho;
    cam.ortho_half_height_m = 0.6;
    const int w = 400, h = 300;
    RenderOptions opt = smallOptions(w, h);
    opt.msaa_samples = msaa;
    Renderer renderer(opt);
    const Image img = renderer.render(scene, cam);
    const ProjectedPoint p = projectToPixel(cam, w, h, c);
    ASSERT_TRUE(p.in_front);
    const int cx = static_cast<int>(p.pixel.x()), cy = static_cast<int>(p.pixel.y());
    ASSERT_GT(std::abs(cx - w / 2) + std::abs(cy - h / 2), 20) << "test needs an off-centre sphere";
    const std::uint8_t* px = testing::checkedAt(img, cx, cy);
    EXPECT_GT(px[0], 120) << "ortho=" << ortho;
    EXPECT_GT(px[0], px[1] + 60);
    EXPECT_GT(px[0], px[2] + 60);
    // Projected radius in pixels: perspective f * r / depth (approximately, for a small
    // sphere), orthographic r * (h / 2) / half_height.
    const double f_px = 0.5 * h / std::tan(0.5 * cam.fov_y_deg * M_PI / 180.0);
    const double r_px = ortho ? r * 0.5 * h / cam.ortho_half_height_m : f_px * r / p.depth_m;
    const Vec2 dirs[] = {Vec2(1, 0), Vec2(-1, 0), Vec2(0, 1), Vec2(0, -1)};
    for (const Vec2& d : dirs) {
      const Vec2 in = p.pixel + 0.75 * r_px * d, out = p.pixel + 1.25 * r_px * d;
      const std::uint8_t* pin =
          testing::checkedAt(img, static_cast<int>(in.x()), static_cast<int>(in.y()));
      EXPECT_GT(pin[0], pin[1] + 40) << "inside the sphere's silhouette, ortho=" << ortho;
      EXPECT_EQ(
          colorDistance(img, static_cast<int>(out.x()), static_cast<int>(out.y()), opt.background),
          0)
          << "outside the silhouette, ortho=" << ortho;
    }
    for (const auto& [x, y] : {std::pair{0, 0}, {w - 1, 0}, {0, h - 1}, {w - 1, h - 1}})
      EXPECT_EQ(colorDistance(img, x, y, opt.background), 0);
  }
}

/// Camera looking straight down at the xy plane with [-1, 1]^2 filling the view.
Camera topCamera() {
  Camera cam;
  cam.eye_W = Vec3(0, 0, 3);
  cam.target_W = Vec3::Zero();
  cam.up_W = Vec3::UnitY();
  cam.orthographic = true;
  cam.ortho_half_height_m = 1.0;
  return cam;
}

TEST(RenderRenderer, TranslucentMeshBlendsOverOpaqueOneRegardlessOfOrder) {
  Scene scene;
  scene.ground.enabled = false;
  SceneMesh front;  // translucent, listed first: must still be drawn after the opaque one
  front.mesh = gridMesh(2, -0.8, 0.2, -0.5, 0.5, 0.2);
  front.color = Vec3(1.0, 1.0, 1.0);
  front.opacity = 0.5;
  front.lit = false;
  SceneMesh back;
  back.mesh = gridMesh(2, -0.2, 0.8, -0.5, 0.5, 0.0);
  back.color = Vec3(0.1, 0.2, 0.8);
  back.lit = false;
  scene.meshes = {front, back};
  RenderOptions opt = smallOptions(200, 200);
  opt.background = Vec3(0, 0, 0);
  Renderer renderer(opt);
  const Camera cam = topCamera();
  const Image img = renderer.render(scene, cam);
  const auto pixelAt = [&](double x, double y) {
    const Vec2 p = projectToPixel(cam, 200, 200, Vec3(x, y, 0)).pixel;
    return std::pair{static_cast<int>(p.x()), static_cast<int>(p.y())};
  };
  auto [ox, oy] = pixelAt(0.0, 0.0);  // overlap
  EXPECT_LE(colorDistance(img, ox, oy, 0.5 * front.color + 0.5 * back.color), 2);
  auto [bx, by] = pixelAt(0.5, 0.0);  // opaque only
  EXPECT_LE(colorDistance(img, bx, by, back.color), 1);
  auto [fx, fy] = pixelAt(-0.5, 0.0);  // translucent over the black background
  EXPECT_LE(colorDistance(img, fx, fy, 0.5 * front.color), 2);
}

TEST(RenderRenderer, ScalarColourMapReachesTheMapEnds) {
  for (ColorMap map : {ColorMap::kViridis, ColorMap::kInferno, ColorMap::kCoolWarm}) {
    Scene scene;
    scene.ground.enabled = false;
    SceneMesh m;
    m.mesh = gridMesh(21, -1.0, 1.0, -1.0, 1.0, 0.0);
    m.lit = false;
    m.color_map = map;
    m.scalar_min = 2.0;
    m.scalar_max = 4.0;
    m.vertex_scalar.resize(m.mesh->numVertices());
    // Left third at the minimum (and below it: clamps), right third above the maximum.
    for (int i = 0; i < m.mesh->numVertices(); ++i) {
      const double x = m.mesh->V(i, 0);
      m.vertex_scalar[i] = x < -0.3 ? (x < -0.6 ? 1.0 : 2.0) : (x > 0.3 ? 5.0 : 3.0 + x);
    }
    scene.meshes.push_back(m);
    Renderer renderer(smallOptions(200, 200));
    const Camera cam = topCamera();
    const Image img = renderer.render(scene, cam);
    const auto at = [&](double x) {
      const Vec2 p = projectToPixel(cam, 200, 200, Vec3(x, 0.1, 0)).pixel;
      return std::pair{static_cast<int>(p.x()), static_cast<int>(p.y())};
    };
    auto [x0, y0] = at(-0.45);
    EXPECT_LE(colorDistance(img, x0, y0, colorMapRgb(map, 0.0)), 1) << colorMapName(map);
    auto [xc, yc] = at(-0.8);  // below the range: clamped to the min colour
    EXPECT_LE(colorDistance(img, xc, yc, colorMapRgb(map, 0.0)), 1) << colorMapName(map);
    auto [x1, y1] = at(0.7);
    EXPECT_LE(colorDistance(img, x1, y1, colorMapRgb(map, 1.0)), 1) << colorMapName(map);
    auto [xm, ym] = at(0.0);  // scalar 3.0: the middle of the map
    EXPECT_LE(colorDistance(img, xm, ym, colorMapRgb(map, 0.5)), 3) << colorMapName(map);
  }
}

TEST(RenderRenderer, ColourBarShowsTheMeshMapAndRange) {
  Scene scene = everythingScene();
  scene.meshes[0].color_map = ColorMap::kInferno;
  const int w = 640, h = 360;
  const auto legend = colorBarLegend(scene, w, h);
  ASSERT_TRUE(legend.has_value());
  EXPECT_EQ(legend->color_map, ColorMap::kInferno);
  EXPECT_DOUBLE_EQ(legend->min, 0.1);
  EXPECT_DOUBLE_EQ(legend->max, 0.4);
  ASSERT_GT(legend->x1 - legend->x0, 4);
  ASSERT_GT(legend->y1 - legend->y0, 100);
  Renderer renderer(smallOptions(w, h));
  const Image img =
      renderer.render(scene, cameraPreset(CameraPreset::kTop, sceneBounds(scene), 16.0 / 9.0));
  const int xm = (legend->x0 + legend->x1) / 2;
  EXPECT_LE(colorDistance(img, xm, legend->y1 - 1, colorMapRgb(ColorMap::kInferno, 0.0)), 3);
  EXPECT_LE(colorDistance(img, xm, legend->y0, colorMapRgb(ColorMap::kInferno, 1.0)), 3);
  EXPECT_LE(
      colorDistance(img, xm, (legend->y0 + legend->y1) / 2, colorMapRgb(ColorMap::kInferno, 0.5)),
      4);
  scene.color_bar.enabled = false;
  EXPECT_FALSE(colorBarLegend(scene, w, h).has_value());
}

TEST(RenderRenderer, StaticMeshesAreUploadedOnce) {
  Scene scene = everythingScene();
  Renderer renderer(smallOptions(160, 120));
  const Camera cam = cameraPreset(CameraPreset::kPerspective, sceneBounds(scene), 4.0 / 3.0);
  renderer.render(scene, cam);
  EXPECT_EQ(renderer.lastStats().meshes_uploaded, 2);
  const Image first = renderer.render(scene, cam);
  EXPECT_EQ(renderer.lastStats().meshes_uploaded, 0);
  EXPECT_EQ(renderer.lastStats().meshes_reused, 2);
  // Deform one mesh (same pointer would be wrong to trust): it is uploaded again.
  auto moved = std::make_shared<TriMesh>(*scene.meshes[1].mesh);
  moved->V.col(2).array() += 0.05;
  scene.meshes[1].mesh = moved;
  const Image second = renderer.render(scene, cam);
  EXPECT_EQ(renderer.lastStats().meshes_uploaded, 1);
  EXPECT_EQ(renderer.lastStats().meshes_reused, 1);
  EXPECT_FALSE(first.rgb == second.rgb);
  // A rigid motion through T_WM needs no upload.
  scene.meshes[0].T_WM.block<3, 1>(0, 3) = Vec3(0.02, 0, 0);
  renderer.render(scene, cam);
  EXPECT_EQ(renderer.lastStats().meshes_uploaded, 0);
}

TEST(RenderRenderer, ReportsContextAndResizes) {
  Renderer renderer(smallOptions(64, 48));
  EXPECT_FALSE(renderer.glRenderer().empty());
  EXPECT_NE(renderer.glVersion().find("Mesa"), std::string::npos) << renderer.glVersion();
  renderer.setSize(33, 17);  // odd sizes work
  const Image img = renderer.render(Scene{}, Camera{});
  EXPECT_EQ(img.width, 33);
  EXPECT_EQ(img.height, 17);
}

TEST(RenderRenderer, RejectsInvalidScenesNamingTheElement) {
  Renderer renderer(smallOptions(32, 32));
  Scene scene;
  SceneMesh m;
  m.mesh = gridMesh(3, 0, 1, 0, 1, 0);
  m.vertex_scalar = VecX::Zero(4);
  scene.meshes.push_back(m);
  try {
    renderer.render(scene, Camera{});
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    EXPECT_NE(std::string(e.what()).find("scene.meshes[0].vertex_scalar"), std::string::npos)
        << e.what();
  }
  scene.meshes.clear();
  scene.links.push_back({Vec3::Zero(), Vec3::UnitX(), -1.0});
  EXPECT_THROW(renderer.render(scene, Camera{}), Error);
  EXPECT_THROW(Renderer(RenderOptions{.width = 0}), Error);
}

}  // namespace
}  // namespace skinbot::report::render
