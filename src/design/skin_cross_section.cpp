#include "design/skin_cross_section.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace skinbot::design {
namespace {

/// Corners where the plane crosses the edges of a simplex (vertex positions p, signed
/// distances d; a vertex with d == 0 counts as positive).
std::vector<Vec3> edgeCrossings(const Vec3* p, const double* d, int n) {
  std::vector<Vec3> out;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if ((d[i] >= 0) != (d[j] >= 0)) out.push_back(p[i] + d[i] / (d[i] - d[j]) * (p[j] - p[i]));
  return out;
}

double polygonArea(const std::vector<Vec2>& q) {
  double a = 0;
  for (size_t i = 0; i < q.size(); ++i) {
    const Vec2& s = q[i];
    const Vec2& t = q[(i + 1) % q.size()];
    a += s.x() * t.y() - s.y() * t.x();
  }
  return 0.5 * a;
}

}  // namespace

CrossSection crossSection(const SkinShell& shell, const Vec3& plane_point,
                          const Vec3& plane_normal) {
  if (!(plane_normal.norm() > 0) || !plane_normal.allFinite())
    throwBadInput("crossSection: the plane normal must be finite and non-zero");
  CrossSection cs;
  cs.origin_W = plane_point;
  cs.normal_W = plane_normal.normalized();
  const Vec3 helper = std::abs(cs.normal_W.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  cs.u_W = cs.normal_W.cross(helper).cross(cs.normal_W).normalized();
  cs.v_W = cs.normal_W.cross(cs.u_W);
  cs.region_names = shell.region_names;
  const MatX3& V = shell.tets.V;
  VecX dist(V.rows());
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    dist[v] = (V.row(v).transpose() - plane_point).dot(cs.normal_W);
  auto toPlane = [&](const Vec3& p) {
    const Vec3 q = p - plane_point;
    return Vec2(q.dot(cs.u_W), q.dot(cs.v_W));
  };
  for (int t = 0; t < shell.tets.numTets(); ++t) {
    Vec3 p[4];
    double d[4];
    bool pos = false, neg = false;
    for (int c = 0; c < 4; ++c) {
      p[c] = V.row(shell.tets.T(t, c)).transpose();
      d[c] = dist[shell.tets.T(t, c)];
      (d[c] >= 0 ? pos : neg) = true;
    }
    if (!pos || !neg) continue;
    const std::vector<Vec3> corners = edgeCrossings(p, d, 4);
    CrossSectionPolygon poly;
    poly.tet = t;
    poly.region = shell.tet_region.size() ? shell.tet_region[t] : 0;
    Vec2 centre = Vec2::Zero();
    for (const Vec3& c : corners) {
      poly.points.push_back(toPlane(c));
      centre += poly.points.back();
    }
    centre /= static_cast<double>(poly.points.size());
    std::sort(poly.points.begin(), poly.points.end(), [&](const Vec2& a, const Vec2& b) {
      return std::atan2(a.y() - centre.y(), a.x() - centre.x()) <
             std::atan2(b.y() - centre.y(), b.x() - centre.x());
    });
    poly.area_m2 = polygonArea(poly.points);
    for (int c = 0; c < 4; ++c) poly.thickness_m += shell.thickness_m[shell.tets.T(t, c)] / 4.0;
    cs.area_m2 += poly.area_m2;
    cs.polygons.push_back(std::move(poly));
  }
  auto outline = [&](const MatX3i& faces, std::vector<std::array<Vec2, 2>>& out) {
    for (Eigen::Index f = 0; f < faces.rows(); ++f) {
      Vec3 p[3];
      double d[3];
      for (int c = 0; c < 3; ++c) {
        p[c] = V.row(faces(f, c)).transpose();
        d[c] = dist[faces(f, c)];
      }
      const std::vector<Vec3> x = edgeCrossings(p, d, 3);
      if (x.size() == 2) out.push_back({toPlane(x[0]), toPlane(x[1])});
    }
  };
  outline(shell.outer_faces, cs.outer_segments);
  outline(shell.inner_faces, cs.inner_segments);
  return cs;
}

}  // namespace skinbot::design
