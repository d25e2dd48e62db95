#pragma once
// Shared set-up for the skin tests: a built-in robot's remeshed body and skin shell, and
// independent geometric checks (tet faces, point-triangle distance).
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <filesystem>
#include <map>
#include <string>

#include "design/body_shape.h"
#include "design/robot_spec.h"
#include "design/skin_shell.h"
#include "mesh/remesh_implicit.h"

namespace skin_test {

using namespace skinbot;

struct RobotSkin {
  design::RobotSpec robot;
  design::BodyShape shape;
  TriMesh outer;
  mesh::RemeshReport remesh;
  design::SkinShell shell;
};

/// Seed paper skin vertex counts (one layer: outer surface = half of them).
inline int paperSkinVertices(const std::string& name) {
  return name == "beetle" ? 14152 : name == "monster" ? 16624 : 18261;
}

inline RobotSkin buildRobotSkin(const std::string& name, design::SkinShellOptions so = {}) {
  RobotSkin s;
  s.robot =
      design::loadRobot(std::filesystem::path(SKINBOT_SOURCE_DIR) / "robots" / name / "robot.toml");
  s.shape = design::loadBodyShape(*s.robot.body.shape, s.robot);
  mesh::RemeshOptions ro;
  ro.target_vertices = paperSkinVertices(name) / 2;
  ro.target_edge_length_m =
      mesh::edgeLengthForVertexCount(s.robot.skin_area_m2, ro.target_vertices);
  s.outer = mesh::remeshImplicit(s.shape.shape, ro, &s.remesh);
  s.shell =
      design::buildSkinShell(s.outer, s.shape.shape, s.robot.skin, s.robot.foot_zone_height_m, so);
  return s;
}

/// Oriented triangle key: rotated so the smallest index comes first.
inline std::array<int, 3> rotatedKey(int a, int b, int c) {
  if (b < a && b < c) return {b, c, a};
  if (c < a && c < b) return {c, a, b};
  return {a, b, c};
}

/// Faces of all tets, oriented outward from their tet, keyed by sorted vertex triple:
/// value = (number of tets sharing it, the oriented key of the first one).
inline std::map<std::array<int, 3>, std::pair<int, std::array<int, 3>>> tetFaces(const TetMesh& m) {
  std::map<std::array<int, 3>, std::pair<int, std::array<int, 3>>> faces;
  // Faces of a positive tet (0,1,2,3), outward.
  static constexpr int kF[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  for (int t = 0; t < m.numTets(); ++t)
    for (const auto& f : kF) {
      const int a = m.T(t, f[0]), b = m.T(t, f[1]), c = m.T(t, f[2]);
      std::array<int, 3> s = {a, b, c};
      std::sort(s.begin(), s.end());
      auto [it, fresh] = faces.try_emplace(s, 0, rotatedKey(a, b, c));
      it->second.first++;
    }
  return faces;
}

/// Distance from p to triangle (a, b, c) (Ericson, Real-Time Collision Detection 5.1.5).
inline double pointTriangleDistance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

/// Unsigned distance from p to a triangle mesh (brute force).
inline double distanceToMesh(const Vec3& p, const TriMesh& m) {
  double best = 1e300;
  for (int f = 0; f < m.numFaces(); ++f)
    best = std::min(
        best, pointTriangleDistance(p, m.V.row(m.F(f, 0)), m.V.row(m.F(f, 1)), m.V.row(m.F(f, 2))));
  return best;
}

}  // namespace skin_test
