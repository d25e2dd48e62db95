#include "mesh/mesh_primitives.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.h"

namespace skinbot::mesh {
namespace {

/// Builds a TriMesh from vertices in F and faces, mapping vertices to the world.
TriMesh finish(const std::vector<Vec3>& v, const std::vector<Eigen::Vector3i>& f,
               const Frame& frame) {
  TriMesh m;
  m.V.resize(static_cast<Eigen::Index>(v.size()), 3);
  m.F.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (size_t i = 0; i < v.size(); ++i)
    m.V.row(static_cast<Eigen::Index>(i)) = frame.apply(v[i]).transpose();
  for (size_t i = 0; i < f.size(); ++i) m.F.row(static_cast<Eigen::Index>(i)) = f[i].transpose();
  return m;
}

void requirePositive(double x, const char* what) {
  if (!(x > 0) || !std::isfinite(x))
    throwBadInput(std::string("mesh primitive: ") + what + " must be > 0, got " +
                  std::to_string(x));
}

/// Rings of a surface of revolution about z: ring k has `segments` vertices at height z[k]
/// and radius r[k] > 0, plus a pole vertex at each end (the ends have radius 0 implied).
TriMesh revolve(const std::vector<double>& r, const std::vector<double>& z, double z_bottom,
                double z_top, int segments, const Frame& frame) {
  const int n = segments;
  const int rings = static_cast<int>(r.size());
  std::vector<Vec3> v;
  std::vector<Eigen::Vector3i> f;
  v.emplace_back(0, 0, z_bottom);  // 0: bottom pole
  for (int k = 0; k < rings; ++k)
    for (int i = 0; i < n; ++i) {
      const double a = 2 * std::numbers::pi * i / n;
      v.emplace_back(r[static_cast<size_t>(k)] * std::cos(a),
                     r[static_cast<size_t>(k)] * std::sin(a), z[static_cast<size_t>(k)]);
    }
  const int top = static_cast<int>(v.size());
  v.emplace_back(0, 0, z_top);
  auto id = [&](int k, int i) { return 1 + k * n + (i % n); };
  for (int i = 0; i < n; ++i) f.emplace_back(0, id(0, i + 1), id(0, i));  // bottom, normal -z
  for (int k = 0; k + 1 < rings; ++k)
    for (int i = 0; i < n; ++i) {
      f.emplace_back(id(k, i), id(k, i + 1), id(k + 1, i + 1));
      f.emplace_back(id(k, i), id(k + 1, i + 1), id(k + 1, i));
    }
  for (int i = 0; i < n; ++i) f.emplace_back(top, id(rings - 1, i), id(rings - 1, i + 1));
  return finish(v, f, frame);
}

}  // namespace

Frame frameWithZAxis(const Vec3& origin, const Vec3& z_W) {
  if (!(z_W.norm() > 0)) throwBadInput("frameWithZAxis: zero axis");
  const Vec3 z = z_W.normalized();
  // Deterministic perpendicular: cross with the world axis least aligned with z.
  Eigen::Index k = 0;
  z.cwiseAbs().minCoeff(&k);
  const Vec3 x = Vec3::Unit(k).cross(z).normalized();
  Frame fr;
  fr.R_WF.col(0) = x;
  fr.R_WF.col(1) = z.cross(x);
  fr.R_WF.col(2) = z;
  fr.p_WF = origin;
  return fr;
}

Frame frameFromAxes(const Vec3& origin, const Vec3& x_W, const Vec3& y_W) {
  const Vec3 x = x_W.normalized();
  const Vec3 y0 = y_W - y_W.dot(x) * x;
  if (!(x_W.norm() > 0) || !(y0.norm() > 1e-12 * y_W.norm()))
    throwBadInput("frameFromAxes: axes zero or parallel");
  Frame fr;
  fr.R_WF.col(0) = x;
  fr.R_WF.col(1) = y0.normalized();
  fr.R_WF.col(2) = x.cross(fr.R_WF.col(1));
  fr.p_WF = origin;
  return fr;
}

TriMesh makeBox(const Vec3& size_m, const Frame& frame) {
  for (int k = 0; k < 3; ++k) requirePositive(size_m[k], "box size");
  const Vec3 h = 0.5 * size_m;
  std::vector<Vec3> v;
  for (int i = 0; i < 8; ++i)
    v.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  const std::vector<Eigen::Vector3i> f = {
      {0, 2, 1}, {1, 2, 3},  // -z
      {4, 5, 6}, {5, 7, 6},  // +z
      {0, 1, 4}, {1, 5, 4},  // -y
      {2, 6, 3}, {3, 6, 7},  // +y
      {0, 4, 2}, {2, 4, 6},  // -x
      {1, 3, 5}, {3, 7, 5},  // +x
  };
  return finish(v, f, frame);
}

TriMesh makeCylinder(double radius_m, double length_m, int segments, const Frame& frame) {
  requirePositive(radius_m, "cylinder radius");
  requirePositive(length_m, "cylinder length");
  if (segments < 3) throwBadInput("makeCylinder: segments must be >= 3");
  return revolve({radius_m, radius_m}, {-0.5 * length_m, 0.5 * length_m}, -0.5 * length_m,
                 0.5 * length_m, segments, frame);
}

TriMesh makeSphere(double radius_m, int segments, int rings, const Frame& frame) {
  requirePositive(radius_m, "sphere radius");
  if (segments < 3 || rings < 2) throwBadInput("makeSphere: segments >= 3 and rings >= 2");
  std::vector<double> r, z;
  for (int k = 1; k < rings; ++k) {
    const double th = std::numbers::pi * k / rings;  // from the bottom pole
    r.push_back(radius_m * std::sin(th));
    z.push_back(-radius_m * std::cos(th));
  }
  return revolve(r, z, -radius_m, radius_m, segments, frame);
}

TriMesh makeCapsule(double radius_m, double length_m, int segments, int rings_per_cap,
                    const Frame& frame) {
  requirePositive(radius_m, "capsule radius");
  if (!(length_m >= 0)) throwBadInput("makeCapsule: length must be >= 0");
  if (segments < 3 || rings_per_cap < 1)
    throwBadInput("makeCapsule: segments >= 3 and rings_per_cap >= 1");
  if (length_m == 0) return makeSphere(radius_m, segments, 2 * rings_per_cap, frame);
  std::vector<double> r, z;
  const double h = 0.5 * length_m;
  for (int k = 1; k <= rings_per_cap; ++k) {  // bottom cap, up to the equator
    const double th = 0.5 * std::numbers::pi * k / rings_per_cap;
    r.push_back(radius_m * std::sin(th));
    z.push_back(-h - radius_m * std::cos(th));
  }
  for (int k = rings_per_cap; k >= 1; --k) {  // top cap, from the equator
    const double th = 0.5 * std::numbers::pi * k / rings_per_cap;
    r.push_back(radius_m * std::sin(th));
    z.push_back(h + radius_m * std::cos(th));
  }
  return revolve(r, z, -h - radius_m, h + radius_m, segments, frame);
}

TriMesh concatenateMeshes(const TriMesh& a, const TriMesh& b) {
  TriMesh m;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.V.topRows(a.V.rows()) = a.V;
  m.V.bottomRows(b.V.rows()) = b.V;
  m.F.topRows(a.F.rows()) = a.F;
  m.F.bottomRows(b.F.rows()) = b.F.array() + static_cast<int>(a.V.rows());
  return m;
}

TriMesh translatedMesh(const TriMesh& m, const Vec3& t) {
  TriMesh r = m;
  r.V.rowwise() += t.transpose();
  return r;
}

}  // namespace skinbot::mesh
