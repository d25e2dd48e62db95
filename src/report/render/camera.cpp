#include "report/render/camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"

namespace skinbot::report::render {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

/// Orthonormal camera basis: forward f (eye to target), right r, up u.
struct Basis {
  Vec3 f, r, u;
};

Basis lookAtBasis(const Vec3& forward, const Vec3& up_hint) {
  Basis b;
  b.f = forward.normalized();
  Vec3 r = b.f.cross(up_hint);
  if (r.norm() < 1e-9 * up_hint.norm()) {
    // Up hint parallel to the view direction: pick the world axis least aligned with it.
    Vec3 alt = std::abs(b.f.y()) < 0.9 ? Vec3::UnitY() : Vec3::UnitX();
    r = b.f.cross(alt);
  }
  b.r = r.normalized();
  b.u = b.r.cross(b.f);
  return b;
}

/// Direction from the target towards the eye for a preset, and the up hint.
void presetDirection(CameraPreset preset, Vec3* to_eye, Vec3* up) {
  *up = Vec3::UnitZ();
  switch (preset) {
    case CameraPreset::kPerspective:
    case CameraPreset::kFollow: {
      const double az = -50.0 * kDegToRad;  // from +x towards -y: front-right
      const double el = 24.0 * kDegToRad;
      *to_eye = Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      return;
    }
    case CameraPreset::kTop:
      *to_eye = Vec3::UnitZ();
      *up = Vec3::UnitY();
      return;
    case CameraPreset::kSide:
      *to_eye = -Vec3::UnitY();
      return;
    case CameraPreset::kFront:
      *to_eye = Vec3::UnitX();
      return;
  }
  throwInternal("cameraPreset: unknown preset");
}

}  // namespace

Camera cameraPreset(CameraPreset preset, const Box3& bounds_W, double aspect,
                    const std::optional<Vec3>& follow_target_W, double margin) {
  if (bounds_W.empty()) throwBadInput("cameraPreset: the bounds box is empty (nothing to frame)");
  if (!(aspect > 0.0) || !std::isfinite(aspect))
    throwBadInput("cameraPreset: aspect (width/height) must be > 0, got " + std::to_string(aspect));
  if (!(margin >= 0.0 && margin < 0.9))
    throwBadInput("cameraPreset: margin must be in [0, 0.9), got " + std::to_string(margin));

  Box3 box = bounds_W;
  if (preset == CameraPreset::kFollow && follow_target_W) {
    const Vec3 shift = *follow_target_W - box.center();
    box.min += shift;
    box.max += shift;
  }
  // Give degenerate (flat or point) boxes a tiny extent so the fit stays finite.
  const Vec3 pad = (Vec3::Constant(1e-3) - box.size()).cwiseMax(0.0) * 0.5;
  box.min -= pad;
  box.max += pad;

  Vec3 to_eye, up;
  presetDirection(preset, &to_eye, &up);
  const Basis b = lookAtBasis(-to_eye, up);
  const Vec3 c = box.center();

  Camera cam;
  cam.target_W = c;
  cam.up_W = up;
  const double keep = 1.0 - margin;
  if (preset == CameraPreset::kPerspective || preset == CameraPreset::kFollow) {
    cam.orthographic = false;
    const double ty = std::tan(0.5 * cam.fov_y_deg * kDegToRad) * keep;
    const double tx = ty * aspect;
    // Corner k lies in view when |a| <= tx (D + e) and |b| <= ty (D + e), with a, b, e its
    // offsets from the target along right, up and forward and D the eye distance.
    double dist = 0.0;
    for (int k = 0; k < 8; ++k) {
      const Vec3 d = box.corner(k) - c;
      const double a = d.dot(b.r), v = d.dot(b.u), e = d.dot(b.f);
      dist = std::max({dist, std::abs(a) / tx - e, std::abs(v) / ty - e});
    }
    cam.eye_W = c - dist * b.f;
  } else {
    cam.orthographic = true;
    double half_h = 0.0, back = 0.0;
    for (int k = 0; k < 8; ++k) {
      const Vec3 d = box.corner(k) - c;
      half_h = std::max({half_h, std::abs(d.dot(b.u)), std::abs(d.dot(b.r)) / aspect});
      back = std::max(back, -d.dot(b.f));
    }
    cam.ortho_half_height_m = half_h / keep;
    // Stand well outside the box so every corner is in front of the camera.
    cam.eye_W = c - (back + box.size().norm() + 0.1) * b.f;
  }
  return cam;
}

Mat4 viewMatrix(const Camera& camera) {
  const Vec3 fwd = camera.target_W - camera.eye_W;
  if (!(fwd.norm() > 0.0))
    throwBadInput("viewMatrix: camera eye and target coincide (both at (" +
                  std::to_string(camera.eye_W.x()) + ", " + std::to_string(camera.eye_W.y()) +
                  ", " + std::to_string(camera.eye_W.z()) + "))");
  const Basis b = lookAtBasis(fwd, camera.up_W);
  Mat4 V = Mat4::Identity();
  V.block<1, 3>(0, 0) = b.r.transpose();
  V.block<1, 3>(1, 0) = b.u.transpose();
  V.block<1, 3>(2, 0) = -b.f.transpose();
  V(0, 3) = -b.r.dot(camera.eye_W);
  V(1, 3) = -b.u.dot(camera.eye_W);
  V(2, 3) = b.f.dot(camera.eye_W);
  return V;
}

Mat4 projectionMatrix(const Camera& camera, double aspect, double near_m, double far_m) {
  Mat4 P = Mat4::Zero();
  const double n = near_m, f = far_m;
  if (camera.orthographic) {
    const double h = camera.ortho_half_height_m, w = h * aspect;
    P(0, 0) = 1.0 / w;
    P(1, 1) = 1.0 / h;
    P(2, 2) = -2.0 / (f - n);
    P(2, 3) = -(f + n) / (f - n);
    P(3, 3) = 1.0;
  } else {
    const double t = 1.0 / std::tan(0.5 * camera.fov_y_deg * kDegToRad);
    P(0, 0) = t / aspect;
    P(1, 1) = t;
    P(2, 2) = -(f + n) / (f - n);
    P(2, 3) = -2.0 * f * n / (f - n);
    P(3, 2) = -1.0;
  }
  return P;
}

ProjectedPoint projectToPixel(const Camera& camera, int width, int height, const Vec3& p_W) {
  const double aspect = static_cast<double>(width) / height;
  const Vec4 p_C = viewMatrix(camera) * p_W.homogeneous();
  const Vec4 clip = projectionMatrix(camera, aspect, 1.0, 2.0) * p_C;
  ProjectedPoint out;
  out.depth_m = -p_C.z();
  out.in_front = out.depth_m > 0.0;
  const double ndc_x = clip.x() / clip.w(), ndc_y = clip.y() / clip.w();
  out.pixel = Vec2(0.5 * (ndc_x + 1.0) * width, 0.5 * (1.0 - ndc_y) * height);
  return out;
}

}  // namespace skinbot::report::render
