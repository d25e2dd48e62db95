// Camera presets and projection: no OpenGL involved.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "core/error.h"
#include "report/render/camera.h"

namespace skinbot::report::render {
namespace {

Box3 box(const Vec3& lo, const Vec3& hi) {
  Box3 b;
  b.extend(lo);
  b.extend(hi);
  return b;
}

struct Fit {
  bool all_inside = true;
  double max_extent = 0.0;  // largest |ndc| over the corners, 1 = image edge
};

Fit fitOf(const Camera& cam, const Box3& b, int w, int h) {
  Fit fit;
  for (int k = 0; k < 8; ++k) {
    const ProjectedPoint p = projectToPixel(cam, w, h, b.corner(k));
    const double nx = 2.0 * p.pixel.x() / w - 1.0, ny = 2.0 * p.pixel.y() / h - 1.0;
    fit.all_inside = fit.all_inside && p.in_front && std::abs(nx) <= 1.0 && std::abs(ny) <= 1.0;
    fit.max_extent = std::max({fit.max_extent, std::abs(nx), std::abs(ny)});
  }
  return fit;
}

TEST(RenderCamera, PresetsSeeTheWholeBoxAndFillTheView) {
  const Box3 boxes[] = {box({-0.3, -0.2, 0.0}, {0.3, 0.2, 0.4}),      // robot-like
                        box({1.0, 2.0, 0.0}, {5.0, 2.5, 0.1}),        // long and flat, off-centre
                        box({-0.05, -0.05, 0.0}, {0.05, 0.05, 2.0}),  // a pole
                        box({0.0, 0.0, 0.0}, {1.0, 1.0, 0.0})};       // flat on the ground
  const CameraPreset presets[] = {CameraPreset::kPerspective, CameraPreset::kFollow,
                                  CameraPreset::kTop, CameraPreset::kSide, CameraPreset::kFront};
  const int sizes[][2] = {{1280, 720}, {600, 800}, {101, 77}};
  for (const Box3& b : boxes)
    for (CameraPreset p : presets)
      for (const auto& s : sizes) {
        const Camera cam = cameraPreset(p, b, static_cast<double>(s[0]) / s[1]);
        const Fit fit = fitOf(cam, b, s[0], s[1]);
        EXPECT_TRUE(fit.all_inside) << "preset " << static_cast<int>(p) << " size " << s[0] << "x"
                                    << s[1] << " box min " << b.min.transpose();
        // Auto-fitted: the box reaches the margin (8 % by default), it is not a tiny speck.
        EXPECT_GT(fit.max_extent, 0.85) << "preset " << static_cast<int>(p);
        EXPECT_LE(fit.max_extent, 0.92 + 1e-9) << "preset " << static_cast<int>(p);
      }
}

TEST(RenderCamera, FollowCentresOnTargetAndKeepsDistance) {
  const Box3 robot = box({-0.3, -0.2, 0.0}, {0.3, 0.2, 0.4});
  const Camera a = cameraPreset(CameraPreset::kFollow, robot, 16.0 / 9.0, Vec3(0, 0, 0.2));
  const Camera b = cameraPreset(CameraPreset::kFollow, robot, 16.0 / 9.0, Vec3(3.0, 1.0, 0.2));
  const ProjectedPoint pb = projectToPixel(b, 1280, 720, Vec3(3.0, 1.0, 0.2));
  EXPECT_NEAR(pb.pixel.x(), 640.0, 1e-6);
  EXPECT_NEAR(pb.pixel.y(), 360.0, 1e-6);
  EXPECT_NEAR((a.eye_W - a.target_W).norm(), (b.eye_W - b.target_W).norm(), 1e-9);
  EXPECT_TRUE((b.eye_W - a.eye_W).isApprox(Vec3(3.0, 1.0, 0.0), 1e-9));
  // The moved box is fully in view around the new target.
  Box3 moved = robot;
  moved.min += Vec3(3.0, 1.0, 0.0);
  moved.max += Vec3(3.0, 1.0, 0.0);
  EXPECT_TRUE(fitOf(b, moved, 1280, 720).all_inside);
}

TEST(RenderCamera, PresetAxesFollowTheRobotConventions) {
  const Box3 b = box({-1, -1, 0}, {1, 1, 1});
  const auto px = [&](CameraPreset p, const Vec3& q) {
    return projectToPixel(cameraPreset(p, b, 1.0), 500, 500, q).pixel;
  };
  const Vec3 c = b.center();
  // Top: +x to the right, +y up in the image (smaller row index).
  EXPECT_GT(px(CameraPreset::kTop, c + Vec3::UnitX() * 0.5).x(), 250.0 + 1.0);
  EXPECT_LT(px(CameraPreset::kTop, c + Vec3::UnitY() * 0.5).y(), 250.0 - 1.0);
  // Side (from the robot's right): +x to the right, +z up.
  EXPECT_GT(px(CameraPreset::kSide, c + Vec3::UnitX() * 0.5).x(), 250.0 + 1.0);
  EXPECT_LT(px(CameraPreset::kSide, c + Vec3::UnitZ() * 0.5).y(), 250.0 - 1.0);
  // Front (facing the robot): its left (+y) appears on the image's right.
  EXPECT_GT(px(CameraPreset::kFront, c + Vec3::UnitY() * 0.5).x(), 250.0 + 1.0);
  // 3/4 view from front-right and above: the camera is at +x, -y, +z of the target.
  const Camera persp = cameraPreset(CameraPreset::kPerspective, b, 1.0);
  const Vec3 d = persp.eye_W - persp.target_W;
  EXPECT_GT(d.x(), 0.0);
  EXPECT_LT(d.y(), 0.0);
  EXPECT_GT(d.z(), 0.0);
  EXPECT_FALSE(persp.orthographic);
  EXPECT_TRUE(cameraPreset(CameraPreset::kTop, b, 1.0).orthographic);
}

TEST(RenderCamera, ProjectionMatchesPinholeModel) {
  Camera cam;
  cam.eye_W = Vec3(0, -3, 0);
  cam.target_W = Vec3::Zero();
  cam.fov_y_deg = 60.0;
  // A point 0.5 m right (+x) and 0.25 m up, 3 m in front.
  const ProjectedPoint p = projectToPixel(cam, 800, 600, Vec3(0.5, 0.0, 0.25));
  const double f_px = 300.0 / std::tan(M_PI / 6.0);  // (height / 2) / tan(fov / 2)
  EXPECT_NEAR(p.pixel.x(), 400.0 + f_px * 0.5 / 3.0, 1e-9);
  EXPECT_NEAR(p.pixel.y(), 300.0 - f_px * 0.25 / 3.0, 1e-9);
  EXPECT_NEAR(p.depth_m, 3.0, 1e-12);
  EXPECT_TRUE(p.in_front);
  EXPECT_FALSE(projectToPixel(cam, 800, 600, Vec3(0, -4, 0)).in_front);
}

TEST(RenderCamera, RejectsBadInput) {
  Camera cam;
  cam.eye_W = cam.target_W;
  EXPECT_THROW(viewMatrix(cam), Error);
  EXPECT_THROW(cameraPreset(CameraPreset::kTop, Box3{}, 1.0), Error);
  EXPECT_THROW(cameraPreset(CameraPreset::kTop, box({0, 0, 0}, {1, 1, 1}), 0.0), Error);
  EXPECT_THROW(cameraPreset(CameraPreset::kTop, box({0, 0, 0}, {1, 1, 1}), 1.0, {}, 0.95), Error);
}

}  // namespace
}  // namespace skinbot::report::render
