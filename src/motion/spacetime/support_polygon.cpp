#include "motion/spacetime/support_polygon.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "physics/contact/support_polygon.h"

namespace skinbot::motion {
double SupportPolygon::margin(const Vec2& p) const {
  if (edges.empty()) return -std::numeric_limits<double>::infinity();
  double m = std::numeric_limits<double>::infinity();
  for (const HalfPlane& e : edges) m = std::min(m, e.offset - e.normal.dot(p));
  return m;
}

SupportPolygon convexSupportPolygon(const std::vector<Vec2>& points, double inset_m) {
  if (!(inset_m >= 0)) throwBadInput("convexSupportPolygon: inset_m must be >= 0");
  // The hull is the contact layer's (one convex hull in the tree); this adds the half-planes.
  const std::vector<Vec2> hull = physics::contact::supportPolygon(points);
  SupportPolygon poly;
  poly.vertices = hull;
  if (hull.size() < 3) return poly;
  for (size_t i = 0; i < hull.size(); ++i) {
    const Vec2& a = hull[i];
    const Vec2& b = hull[(i + 1) % hull.size()];
    const Vec2 d = (b - a).normalized();
    HalfPlane e;
    e.normal = Vec2(d.y(), -d.x());  // right of a counter-clockwise edge: outward
    e.offset = e.normal.dot(a) - inset_m;
    poly.edges.push_back(e);
  }
  return poly;
}

std::vector<Vec2> circlePoints(const Vec2& centre, double radius_m, int count) {
  if (count < 3 || !(radius_m > 0)) {
    throwBadInput("circlePoints: need count >= 3 and radius_m > 0");
  }
  std::vector<Vec2> pts;
  for (int i = 0; i < count; ++i) {
    const double a = 2.0 * M_PI * i / count;
    pts.push_back(centre + radius_m * Vec2(std::cos(a), std::sin(a)));
  }
  return pts;
}

}  // namespace skinbot::motion
