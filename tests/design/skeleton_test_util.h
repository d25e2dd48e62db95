#pragma once
// Brute-force geometry used by the skeletal line and embedding tests, independent of the
// CGAL queries the library uses: inside by ray parity, distance by closest points.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "io/mesh_io.h"
#include "mesh/tri_mesh.h"

namespace skinbot::test {

/// True if p is inside the closed mesh: crossings of a ray in a fixed, generic direction.
inline bool insideByParity(const TriMesh& m, const Vec3& p) {
  const Vec3 d = Vec3(0.5773, 0.5792, 0.5754).normalized();
  int hits = 0;
  for (int f = 0; f < m.numFaces(); ++f) {
    const Vec3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const Vec3 e1 = b - a, e2 = c - a, h = d.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-18) continue;
    const Vec3 s = p - a;
    const double u = s.dot(h) / det;
    if (u < 0 || u > 1) continue;
    const Vec3 q = s.cross(e1);
    const double v = d.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    if (e2.dot(q) / det > 0) ++hits;
  }
  return hits % 2 == 1;
}

/// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5).
inline Vec3 closestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double den = 1 / (va + vb + vc);
  return a + ab * (vb * den) + ac * (vc * den);
}

/// Unsigned distance from p to the mesh surface (m).
inline double distanceToMesh(const TriMesh& m, const Vec3& p) {
  double best = std::numeric_limits<double>::max();
  for (int f = 0; f < m.numFaces(); ++f) {
    const Vec3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    best = std::min(best, (closestOnTriangle(p, a, b, c) - p).squaredNorm());
  }
  return std::sqrt(best);
}

/// The third-party cow mesh, kept in the repository (robots/cow/ORIGIN.md).
inline std::filesystem::path cowMeshPath() {
  return std::filesystem::path(SKINBOT_SOURCE_DIR) / "robots" / "cow" / "cow.obj";
}

/// The cow in the robot's world frame, placed by hand (the intake stage will do this):
/// 0.45 m long along x (its head is at +x), y up -> z up (x, y, z) -> (x, -z, y), centred
/// in x and y, standing on z = 0.
inline TriMesh cowInWorldFrame() {
  TriMesh m = io::readMesh(cowMeshPath());
  const double s = 0.45 / (m.V.col(0).maxCoeff() - m.V.col(0).minCoeff());
  MatX3 W(m.numVertices(), 3);
  for (int i = 0; i < m.numVertices(); ++i) W.row(i) << m.V(i, 0), -m.V(i, 2), m.V(i, 1);
  W *= s;
  W.col(0).array() -= 0.5 * (W.col(0).maxCoeff() + W.col(0).minCoeff());
  W.col(1).array() -= 0.5 * (W.col(1).maxCoeff() + W.col(1).minCoeff());
  W.col(2).array() -= W.col(2).minCoeff();
  m.V = W;
  return m;
}

}  // namespace skinbot::test
