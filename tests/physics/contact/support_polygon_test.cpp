// Support polygon (convex hull of contact points) and the signed distance to it: properties of
// the hull (contains the points, convex, counter-clockwise, invariant to order and to rigid
// motions), degenerate inputs, and the distance against brute-force sampling.
#include "physics/contact/support_polygon.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "core/error.h"

using namespace skinbot;
using skinbot::physics::contact::signedDistanceToPolygon;
using skinbot::physics::contact::supportPolygon;

namespace {

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

/// Random contact points of a foot-sized patch (0.1 m) around `centre`.
std::vector<Vec2> randomPoints(std::mt19937& rng, int n, const Vec2& centre = Vec2::Zero()) {
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  std::vector<Vec2> p(static_cast<size_t>(n));
  for (Vec2& q : p) q = centre + Vec2(u(rng), u(rng));
  return p;
}

/// True if a and b are the same cyclic sequence of points (within tol, m).
bool sameCycle(const std::vector<Vec2>& a, const std::vector<Vec2>& b, double tol) {
  if (a.size() != b.size()) return false;
  if (a.empty()) return true;
  for (size_t shift = 0; shift < b.size(); ++shift) {
    bool all = true;
    for (size_t i = 0; i < a.size() && all; ++i)
      all = (a[i] - b[(i + shift) % b.size()]).norm() <= tol;
    if (all) return true;
  }
  return false;
}

/// Ray-casting point-in-polygon (independent of the half-plane test in the library).
bool insideByRayCasting(const Vec2& p, const std::vector<Vec2>& poly) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

/// Distance to the boundary by sampling each edge at `samples` points (error <= edge / samples).
double sampledBoundaryDistance(const Vec2& p, const std::vector<Vec2>& poly, int samples) {
  double d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % poly.size()];
    for (int s = 0; s <= samples; ++s) {
      const double t = static_cast<double>(s) / samples;
      d = std::min(d, (p - (a + t * (b - a))).norm());
    }
  }
  return d;
}

}  // namespace

TEST(SupportPolygon, HullOfRandomPointsContainsThemAndIsConvexCounterClockwise) {
  std::mt19937 rng(901);
  for (int trial = 0; trial < 50; ++trial) {
    const std::vector<Vec2> p = randomPoints(rng, 3 + trial * 4, Vec2(0.3, -0.2));
    const std::vector<Vec2> h = supportPolygon(p);
    ASSERT_GE(h.size(), 3u) << "trial " << trial;
    // Strictly convex and counter-clockwise: every turn is a left turn.
    for (size_t i = 0; i < h.size(); ++i)
      EXPECT_GT(cross(h[i], h[(i + 1) % h.size()], h[(i + 2) % h.size()]), 0.0)
          << "trial " << trial << " vertex " << i;
    // Every hull vertex is an input point; every input point is inside or on the hull.
    for (const Vec2& v : h)
      EXPECT_TRUE(std::any_of(p.begin(), p.end(), [&](const Vec2& q) { return q == v; }));
    for (const Vec2& q : p) EXPECT_GE(signedDistanceToPolygon(q, h), -1e-15);
    // The first vertex is the lexicographically smallest point.
    const Vec2 lo = *std::min_element(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) {
      return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
    });
    EXPECT_EQ(h.front(), lo);
  }
}

TEST(SupportPolygon, HullDoesNotDependOnInputOrder) {
  std::mt19937 rng(902);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Vec2> p = randomPoints(rng, 40);
    const std::vector<Vec2> h = supportPolygon(p);
    std::shuffle(p.begin(), p.end(), rng);
    EXPECT_EQ(supportPolygon(p), h) << "trial " << trial;
    std::reverse(p.begin(), p.end());
    EXPECT_EQ(supportPolygon(p), h) << "trial " << trial;
  }
}

TEST(SupportPolygon, HullMovesWithTheContactPointsUnderRotationAndTranslation) {
  std::mt19937 rng(903);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), shift(-2.0, 2.0);
  for (int trial = 0; trial < 30; ++trial) {
    const std::vector<Vec2> p = randomPoints(rng, 30);
    const Eigen::Rotation2Dd R(angle(rng));
    const Vec2 t(shift(rng), shift(rng));
    std::vector<Vec2> moved;
    for (const Vec2& q : p) moved.push_back(R * q + t);
    std::vector<Vec2> expected;
    for (const Vec2& v : supportPolygon(p)) expected.push_back(R * v + t);
    EXPECT_TRUE(sameCycle(supportPolygon(moved), expected, 1e-12)) << "trial " << trial;
  }
}

TEST(SupportPolygon, DuplicatesAndCollinearPointsAreDropped) {
  std::mt19937 rng(904);
  // Every point three times: the same hull as once.
  std::vector<Vec2> p = randomPoints(rng, 25);
  const std::vector<Vec2> h = supportPolygon(p);
  std::vector<Vec2> tripled;
  for (int r = 0; r < 3; ++r) tripled.insert(tripled.end(), p.begin(), p.end());
  EXPECT_EQ(supportPolygon(tripled), h);
  // A 5 x 5 grid of a foot's sole vertices: 16 boundary points, 4 hull corners (the points on the
  // sides are collinear), counter-clockwise from the lower left.
  std::vector<Vec2> grid;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) grid.emplace_back(0.01 * i, 0.02 * j);
  const std::vector<Vec2> sq = supportPolygon(grid);
  const std::vector<Vec2> corners = {Vec2(0, 0), Vec2(0.04, 0), Vec2(0.04, 0.08), Vec2(0, 0.08)};
  EXPECT_TRUE(sameCycle(sq, corners, 1e-15)) << sq.size() << " vertices";
  EXPECT_EQ(sq.front(), Vec2(0, 0));
  // Points on a tilted line (round-off makes them not exactly collinear): its two ends.
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec2> line;
  for (int i = 0; i < 30; ++i) {
    const double s = u(rng);
    line.push_back(Vec2(0.1, 0.2) + s * Vec2(0.3, 0.7));
  }
  line.push_back(Vec2(0.1, 0.2));
  line.push_back(Vec2(0.4, 0.9));
  const std::vector<Vec2> seg = supportPolygon(line);
  ASSERT_EQ(seg.size(), 2u);
  EXPECT_LT((seg[0] - Vec2(0.1, 0.2)).norm(), 1e-15);
  EXPECT_LT((seg[1] - Vec2(0.4, 0.9)).norm(), 1e-15);
}

TEST(SupportPolygon, FewerThanThreeDistinctPoints) {
  EXPECT_TRUE(supportPolygon({}).empty());
  EXPECT_EQ(supportPolygon({Vec2(1, 2)}), std::vector<Vec2>{Vec2(1, 2)});
  EXPECT_EQ(supportPolygon({Vec2(1, 2), Vec2(1, 2), Vec2(1, 2)}), std::vector<Vec2>{Vec2(1, 2)});
  EXPECT_EQ(supportPolygon({Vec2(3, 0), Vec2(1, 2), Vec2(3, 0)}),
            (std::vector<Vec2>{Vec2(1, 2), Vec2(3, 0)}));
  EXPECT_THROW((void)supportPolygon({Vec2(0, 0), Vec2(std::nan(""), 1)}), Error);
}

TEST(SupportPolygon, SignedDistanceMatchesBruteForce) {
  std::mt19937 rng(905);
  std::uniform_real_distribution<double> q(-0.08, 0.08);
  for (int trial = 0; trial < 10; ++trial) {
    const std::vector<Vec2> h = supportPolygon(randomPoints(rng, 20));
    double perimeter = 0;
    for (size_t i = 0; i < h.size(); ++i) perimeter += (h[(i + 1) % h.size()] - h[i]).norm();
    const int samples = 4000;
    for (int k = 0; k < 200; ++k) {
      const Vec2 p(q(rng), q(rng));
      const double d = signedDistanceToPolygon(p, h);
      const bool inside = insideByRayCasting(p, h);
      const double brute = sampledBoundaryDistance(p, h, samples);
      // Sampling overestimates by at most half a sample spacing on the longest edge.
      EXPECT_LE(std::abs(d), brute + 1e-15);
      EXPECT_GE(std::abs(d), brute - perimeter / samples);
      if (brute > perimeter / samples) EXPECT_EQ(d > 0, inside) << p.transpose();
      // Inside a convex polygon the distance is the smallest distance to an edge's line.
      if (inside) {
        double line_min = std::numeric_limits<double>::infinity();
        for (size_t i = 0; i < h.size(); ++i) {
          const Vec2 e = (h[(i + 1) % h.size()] - h[i]).normalized();
          line_min = std::min(line_min, cross(h[i], h[i] + e, p));
        }
        EXPECT_NEAR(d, line_min, 1e-15);
      }
    }
  }
}

TEST(SupportPolygon, SignedDistanceOfDegenerateAndInvalidPolygons) {
  // A point and a segment have no inside.
  EXPECT_DOUBLE_EQ(signedDistanceToPolygon(Vec2(3, 4), {Vec2(0, 0)}), -5.0);
  EXPECT_DOUBLE_EQ(signedDistanceToPolygon(Vec2(0.5, 2), {Vec2(0, 0), Vec2(1, 0)}), -2.0);
  EXPECT_DOUBLE_EQ(signedDistanceToPolygon(Vec2(-3, 4), {Vec2(0, 0), Vec2(1, 0)}), -5.0);
  // On the boundary: 0; the centre of a unit square: 0.5.
  const std::vector<Vec2> sq = {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)};
  EXPECT_DOUBLE_EQ(signedDistanceToPolygon(Vec2(0.5, 0), sq), 0.0);
  EXPECT_DOUBLE_EQ(signedDistanceToPolygon(Vec2(0.5, 0.5), sq), 0.5);
  EXPECT_DOUBLE_EQ(signedDistanceToPolygon(Vec2(2, 2), sq), -std::sqrt(2.0));
  // Clockwise, non-convex or empty polygons are refused.
  const std::vector<Vec2> cw(sq.rbegin(), sq.rend());
  EXPECT_THROW((void)signedDistanceToPolygon(Vec2(0.5, 0.5), cw), Error);
  const std::vector<Vec2> dart = {Vec2(0, 0), Vec2(1, 0), Vec2(0.5, 0.2), Vec2(0.5, 1)};
  EXPECT_THROW((void)signedDistanceToPolygon(Vec2(0.5, 0.5), dart), Error);
  EXPECT_THROW((void)signedDistanceToPolygon(Vec2(0, 0), {}), Error);
}
