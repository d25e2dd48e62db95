#include "report/render/render_frame.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "core/error.h"

namespace skinbot::report::render {
namespace {

constexpr int kTubeSides = 16;

Instance makeInstance(const Mat4& M, const Vec3& color, double opacity) {
  Instance in;
  const Eigen::Matrix4f f = M.cast<float>();
  std::memcpy(in.model.data(), f.data(), sizeof(in.model));
  in.color = {static_cast<float>(color.x()), static_cast<float>(color.y()),
              static_cast<float>(color.z()), static_cast<float>(opacity)};
  return in;
}

void addPrim(FrameGeometry* fg, Prim p, const Mat4& M, const Vec3& color, double opacity,
             const Vec3& center_W) {
  if (opacity >= 1.0) {
    fg->opaque[p].push_back(makeInstance(M, color, 1.0));
  } else if (opacity > 0.0) {
    fg->translucent.emplace_back(p, makeInstance(M, color, opacity));
    fg->translucent_centers.push_back(center_W);
  }
}

void addTube(FrameGeometry* fg, const MatX3& pts, double radius, bool closed, const Vec3& color,
             double opacity) {
  if (!(opacity > 0.0)) return;
  DynamicDraw d;
  d.first = static_cast<int>(fg->dynamic.indices.size());
  appendTube(pts, radius, closed, kTubeSides, &fg->dynamic);
  d.count = static_cast<int>(fg->dynamic.indices.size()) - d.first;
  d.color = color;
  d.opacity = opacity;
  d.center_W = pts.colwise().mean().transpose();
  if (d.count > 0) fg->tubes.push_back(d);
}

/// 64-bit hash of raw words (a multiply-rotate mix; deterministic, not cryptographic).
class Hasher {
 public:
  void add(std::uint64_t w) {
    h_ ^= w * 0x9e3779b97f4a7c15ull;
    h_ = (h_ << 31 | h_ >> 33) * 0xbf58476d1ce4e5b9ull;
  }
  void addBytes(const void* data, size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    size_t i = 0;
    for (; i + 8 <= bytes; i += 8) {
      std::uint64_t w;
      std::memcpy(&w, p + i, 8);
      add(w);
    }
    std::uint64_t tail = 0;
    std::memcpy(&tail, p + i, bytes - i);
    add(tail ^ (static_cast<std::uint64_t>(bytes) << 56));
  }
  [[nodiscard]] std::uint64_t value() const { return h_ ^ (h_ >> 29); }

 private:
  std::uint64_t h_ = 0x243f6a8885a308d3ull;
};

Mat4 orthoMatrix(double l, double r, double b, double t, double n, double f) {
  Mat4 P = Mat4::Identity();
  P(0, 0) = 2.0 / (r - l);
  P(1, 1) = 2.0 / (t - b);
  P(2, 2) = -2.0 / (f - n);
  P(0, 3) = -(r + l) / (r - l);
  P(1, 3) = -(t + b) / (t - b);
  P(2, 3) = -(f + n) / (f - n);
  return P;
}

}  // namespace

FrameGeometry buildFrameGeometry(const Scene& scene) {
  FrameGeometry fg;
  for (const Capsule& c : scene.links) {
    if ((c.p1_W - c.p0_W).norm() > 1e-12)
      addPrim(&fg, kCylinder, segmentTransform(c.p0_W, c.p1_W, c.radius_m), c.color, c.opacity,
              0.5 * (c.p0_W + c.p1_W));
    if (c.capped) {
      addPrim(&fg, kSphere, sphereTransform(c.p0_W, c.radius_m), c.color, c.opacity, c.p0_W);
      addPrim(&fg, kSphere, sphereTransform(c.p1_W, c.radius_m), c.color, c.opacity, c.p1_W);
    }
  }
  for (const auto* list : {&scene.joints, &scene.points})
    for (const Sphere& s : *list)
      addPrim(&fg, kSphere, sphereTransform(s.center_W, s.radius_m), s.color, s.opacity,
              s.center_W);
  for (const Arrow& a : scene.arrows) {
    const double len = a.vector.norm() * std::abs(a.scale);
    if (!(len > 1e-9)) continue;
    const Vec3 dir = a.vector.normalized() * (a.scale < 0 ? -1.0 : 1.0);
    const double head = std::min(0.35 * len, 5.0 * a.radius_m);
    const Vec3 neck = a.start_W + (len - head) * dir, tip = a.start_W + len * dir;
    if (len - head > 1e-9)
      addPrim(&fg, kCylinder, segmentTransform(a.start_W, neck, a.radius_m), a.color, a.opacity,
              0.5 * (a.start_W + neck));
    addPrim(&fg, kCone, segmentTransform(neck, tip, 2.2 * a.radius_m), a.color, a.opacity,
            0.5 * (neck + tip));
  }
  for (const Polyline& l : scene.polylines) {
    if (l.points_W.rows() < 2) continue;
    addTube(&fg, l.points_W, l.radius_m, l.closed, l.color, l.opacity);
    if (!l.closed) {
      const Vec3 a = l.points_W.row(0), b = l.points_W.row(l.points_W.rows() - 1);
      addPrim(&fg, kSphere, sphereTransform(a, l.radius_m), l.color, l.opacity, a);
      addPrim(&fg, kSphere, sphereTransform(b, l.radius_m), l.color, l.opacity, b);
    }
  }
  for (const FilledPolygon& p : scene.polygons) {
    if (p.opacity > 0.0) {
      DynamicDraw d;
      d.first = static_cast<int>(fg.dynamic.indices.size());
      appendPolygonFan(p.points_W, p.lift_m, &fg.dynamic);
      d.count = static_cast<int>(fg.dynamic.indices.size()) - d.first;
      d.color = p.color;
      d.opacity = p.opacity;
      d.center_W = p.points_W.colwise().mean().transpose() + Vec3(0, 0, p.lift_m);
      if (d.count > 0) fg.polygons.push_back(d);
    }
    if (p.outline_radius_m > 0.0) {
      MatX3 lifted = p.points_W;
      lifted.col(2).array() += p.lift_m;
      addTube(&fg, lifted, p.outline_radius_m, true, p.outline_color, 1.0);
    }
  }
  return fg;
}

std::uint64_t meshContentKey(const SceneMesh& m) {
  Hasher h;
  h.add(static_cast<std::uint64_t>(m.mesh->V.rows()));
  h.add(static_cast<std::uint64_t>(m.mesh->F.rows()));
  h.add(static_cast<std::uint64_t>(m.vertex_scalar.size()));
  h.addBytes(m.mesh->V.data(), sizeof(double) * m.mesh->V.size());
  h.addBytes(m.mesh->F.data(), sizeof(int) * m.mesh->F.size());
  if (m.vertex_scalar.size() > 0)
    h.addBytes(m.vertex_scalar.data(), sizeof(double) * m.vertex_scalar.size());
  return h.value();
}

FrameView frameView(const Scene& scene, const Camera& camera, int width, int height, bool shadows,
                    int shadow_map_size) {
  FrameView fv;
  const double aspect = static_cast<double>(width) / height;
  const Box3 objects = sceneBounds(scene, false);
  const Box3 everything = sceneBounds(scene, true);
  fv.view = viewMatrix(camera);
  const Mat4& V = fv.view;

  // ---- clip range ----
  fv.near_m = camera.near_m;
  fv.far_m = camera.far_m;
  if (fv.near_m == 0.0 || fv.far_m == 0.0) {
    double dmin = std::numeric_limits<double>::infinity(), dmax = -dmin, dmin_obj = dmin;
    for (int k = 0; k < 8 && !everything.empty(); ++k) {
      const double d = viewDepth(V, everything.corner(k));
      dmin = std::min(dmin, d);
      dmax = std::max(dmax, d);
    }
    for (int k = 0; k < 8 && !objects.empty(); ++k)
      dmin_obj = std::min(dmin_obj, viewDepth(V, objects.corner(k)));
    if (everything.empty()) dmin = 0.01, dmax = 100.0;
    if (camera.orthographic) {
      const double pad = 0.01 * (dmax - dmin) + 1e-3;
      fv.near_m = dmin - pad;
      fv.far_m = dmax + pad;
    } else {
      // Near: half the distance to the closest object (not the ground, which may extend
      // under the camera), but no closer than far / 1000 to keep depth precision.
      fv.far_m = 1.02 * std::max(dmax, 1e-3) + 1e-3;
      const double d_near = std::isfinite(dmin_obj) ? dmin_obj : dmin;
      fv.near_m = std::max(0.5 * d_near, 1e-3 * fv.far_m);
    }
  }
  if (!(fv.near_m < fv.far_m) || (!camera.orthographic && !(fv.near_m > 0.0)))
    throwBadInput("renderer: camera clip range must satisfy 0 < near_m < far_m, got near_m = " +
                  std::to_string(fv.near_m) + ", far_m = " + std::to_string(fv.far_m));
  fv.view_proj = projectionMatrix(camera, aspect, fv.near_m, fv.far_m) * V;

  // ---- lights: world-fixed key light (front-right, high), camera-relative fill ----
  fv.forward_W = (camera.target_W - camera.eye_W).normalized();
  const Vec3 right = V.block<1, 3>(0, 0).transpose(), up = V.block<1, 3>(1, 0).transpose();
  fv.key_dir_W = Vec3(0.5, -0.25, 1.0).normalized();
  fv.fill_dir_W = (-fv.forward_W - 0.6 * right + 0.25 * up).normalized();
  fv.shadows = shadows && !objects.empty();
  if (fv.shadows) {
    Camera light;
    light.target_W = objects.center();
    light.eye_W = light.target_W + fv.key_dir_W;
    const Mat4 LV = viewMatrix(light);
    // x/y extent from the shadow casters (their shadows share the light-space x/y); the depth
    // range also covers the ground, which receives them.
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (int k = 0; k < 8; ++k) {
      const Vec3 p = (LV * objects.corner(k).homogeneous()).head<3>();
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
      const Vec3 q = (LV * everything.corner(k).homogeneous()).head<3>();
      lo.z() = std::min(lo.z(), q.z());
      hi.z() = std::max(hi.z(), q.z());
    }
    const double pad = 0.02 * (hi - lo).head<2>().maxCoeff() + 1e-3;
    fv.light_view_proj = orthoMatrix(lo.x() - pad, hi.x() + pad, lo.y() - pad, hi.y() + pad,
                                     -hi.z() - pad, -lo.z() + pad) *
                         LV;
    fv.shadow_texel_m = ((hi - lo).head<2>().maxCoeff() + 2 * pad) / shadow_map_size;
  }
  return fv;
}

}  // namespace skinbot::report::render
