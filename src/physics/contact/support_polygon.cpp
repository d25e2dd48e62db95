#include "physics/contact/support_polygon.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"

namespace skinbot::physics::contact {
namespace {

/// Collinearity tolerance relative to the squared extent of the points (see the header).
constexpr double kCollinearRelative = 1e-12;
/// supportPolygon's output passes with margin; a reflex turn beyond this is not convex.
constexpr double kConvexRelative = 1e-9;

/// z of (a - o) x (b - o): > 0 when o, a, b turn counter-clockwise (m^2).
double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

/// The larger side of the bounding box of `p` (m); 0 for fewer than 2 distinct points.
double extent(const std::vector<Vec2>& p) {
  if (p.empty()) return 0.0;
  Vec2 lo = p.front(), hi = p.front();
  for (const Vec2& q : p) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  return (hi - lo).maxCoeff();
}

/// Distance (m) from p to the segment [a, b] (a == b allowed).
double segmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

/// Throws unless `polygon` (>= 3 vertices) is convex and counter-clockwise.
void checkConvexCcw(const std::vector<Vec2>& polygon) {
  const size_t n = polygon.size();
  const double L = extent(polygon);
  const double tol = kConvexRelative * L * L;
  double area2 = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const Vec2& a = polygon[(i + n - 1) % n];
    const Vec2& b = polygon[i];
    const Vec2& c = polygon[(i + 1) % n];
    if (cross(a, b, c) < -tol)
      throwBadInput("signedDistanceToPolygon: the polygon turns clockwise at vertex " +
                    std::to_string(i) + " of " + std::to_string(n) +
                    " (expected a convex polygon, counter-clockwise, e.g. from supportPolygon)");
    area2 += b.x() * c.y() - c.x() * b.y();
  }
  if (!(area2 > 0.0))
    throwBadInput("signedDistanceToPolygon: the " + std::to_string(n) +
                  "-vertex polygon has no positive area (expected counter-clockwise vertices)");
}

}  // namespace

std::vector<Vec2> supportPolygon(const std::vector<Vec2>& points) {
  for (size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      throwBadInput("supportPolygon: contact point " + std::to_string(i) +
                    " has a non-finite coordinate");
  std::vector<Vec2> p = points;
  std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  const double L = extent(p);
  if (p.empty()) return p;
  if (L == 0.0) return {p.front()};  // every point coincides
  const double tol = kCollinearRelative * L * L;
  // Monotone chain: the lower hull left to right, then the upper hull right to left; a vertex
  // that does not turn counter-clockwise (beyond the tolerance) is dropped.
  std::vector<Vec2> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= tol) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, lower = k + 1; i > 0; --i) {
    while (k >= lower && cross(h[k - 2], h[k - 1], p[i - 1]) <= tol) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);  // the last point is the first
  return h;
}

double signedDistanceToPolygon(const Vec2& point, const std::vector<Vec2>& polygon) {
  const size_t n = polygon.size();
  if (n == 0) throwBadInput("signedDistanceToPolygon: the polygon has no vertices");
  if (n == 1) return -(point - polygon.front()).norm();
  if (n >= 3) checkConvexCcw(polygon);
  double d = std::numeric_limits<double>::infinity();
  bool inside = n >= 3;
  const size_t edges = n == 2 ? 1 : n;
  for (size_t i = 0; i < edges; ++i) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[(i + 1) % n];
    d = std::min(d, segmentDistance(point, a, b));
    if (cross(a, b, point) < 0.0) inside = false;
  }
  return inside ? d : -d;
}

}  // namespace skinbot::physics::contact
