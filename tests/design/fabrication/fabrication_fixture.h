#pragma once
// Shared set-up for the fabrication tests: the beetle's skin at the small (test) size, and
// an independent point-in-solid test (generalized winding number).
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "design/robot_spec.h"
#include "pipeline/skinned_robot.h"

namespace fabrication_test {

using namespace skinbot;

struct BeetleSkin {
  design::RobotSpec robot;
  design::SkinShell shell;
};

/// The beetle's skin at about 3000 vertices (one per test process).
inline const BeetleSkin& beetleSkin() {
  static const BeetleSkin b = [] {
    BeetleSkin s;
    s.robot = design::loadRobot(std::filesystem::path(SKINBOT_SOURCE_DIR) / "robots" / "beetle" /
                                "robot.toml");
    pipeline::SkinnedRobotOptions o;
    o.skin_vertices = 3000;
    s.shell = pipeline::buildSkinnedRobot(s.robot, o).design.shell;
    return s;
  }();
  return b;
}

/// Winding number of closed mesh m about p (1 inside, 0 outside), by solid angles
/// (Van Oosterom and Strackee 1983).
inline double windingNumber(const TriMesh& m, const Vec3& p) {
  double sum = 0;
  for (int f = 0; f < m.numFaces(); ++f) {
    const Vec3 a = m.V.row(m.F(f, 0)).transpose() - p, b = m.V.row(m.F(f, 1)).transpose() - p,
               c = m.V.row(m.F(f, 2)).transpose() - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    sum += 2 * std::atan2(num, den);
  }
  return sum / (4 * std::numbers::pi);
}

inline bool inside(const TriMesh& m, const Vec3& p) { return windingNumber(m, p) > 0.5; }

}  // namespace fabrication_test
