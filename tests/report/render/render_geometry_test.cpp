// CPU geometry of the renderer: winding, normals, tube radius, polygon fans.
#include "report/render/render_geometry.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "render_test_util.h"

namespace skinbot::report::render {
namespace {

Vec3 position(const GeometryBuffer& g, std::uint32_t i) {
  const float* v = &g.vertices[GeometryBuffer::kFloatsPerVertex * i];
  return Vec3(v[0], v[1], v[2]);
}
Vec3 normal(const GeometryBuffer& g, std::uint32_t i) {
  const float* v = &g.vertices[GeometryBuffer::kFloatsPerVertex * i];
  return Vec3(v[3], v[4], v[5]);
}

/// Every triangle is counter-clockwise seen from the side its vertex normals point to (what back
/// face culling relies on), and no triangle is degenerate.
void expectWindingMatchesNormals(const GeometryBuffer& g, const char* what) {
  ASSERT_EQ(g.indices.size() % 3, 0u);
  ASSERT_GT(g.indices.size(), 0u);
  for (size_t t = 0; t < g.indices.size(); t += 3) {
    const std::uint32_t a = g.indices[t], b = g.indices[t + 1], c = g.indices[t + 2];
    const Vec3 n = (position(g, b) - position(g, a)).cross(position(g, c) - position(g, a));
    ASSERT_GT(n.norm(), 1e-12) << what << " triangle " << t / 3 << " is degenerate";
    const Vec3 avg = normal(g, a) + normal(g, b) + normal(g, c);
    EXPECT_GT(n.normalized().dot(avg.normalized()), 0.3) << what << " triangle " << t / 3;
  }
}

TEST(RenderGeometry, UnitPrimitivesAreClosedOutwardAndUnitSized) {
  const GeometryBuffer sphere = unitSphere(32, 16);
  expectWindingMatchesNormals(sphere, "sphere");
  for (std::uint32_t i = 0; i < sphere.numVertices(); ++i) {
    EXPECT_NEAR(position(sphere, i).norm(), 1.0, 1e-6);
    EXPECT_NEAR(normal(sphere, i).dot(position(sphere, i)), 1.0, 1e-6);
  }
  const GeometryBuffer cyl = unitCylinder(32);
  expectWindingMatchesNormals(cyl, "cylinder");
  const GeometryBuffer cone = unitCone(32);
  expectWindingMatchesNormals(cone, "cone");
  for (std::uint32_t i = 0; i < cyl.numVertices(); ++i) {
    const Vec3 p = position(cyl, i);
    EXPECT_LE(p.head<2>().norm(), 1.0 + 1e-6);
    EXPECT_GE(p.z(), -1e-6);
    EXPECT_LE(p.z(), 1.0 + 1e-6);
  }
}

TEST(RenderGeometry, SmoothMeshNormalsPointOutward) {
  const auto mesh = testing::sphereMesh(Vec3(1, 2, 3), 0.5, 24, 12);
  GeometryBuffer g;
  VecX scalar = mesh->V.col(0);
  appendSmoothMesh(*mesh, scalar, &g);
  ASSERT_EQ(g.numVertices(), static_cast<std::uint32_t>(mesh->numVertices()));
  for (std::uint32_t i = 0; i < g.numVertices(); ++i) {
    const Vec3 radial = (position(g, i) - Vec3(1, 2, 3)).normalized();
    EXPECT_GT(normal(g, i).dot(radial), 0.95);
    EXPECT_NEAR(normal(g, i).norm(), 1.0, 1e-6);
    EXPECT_FLOAT_EQ(g.vertices[7 * i + 6], static_cast<float>(scalar[i]));
  }
  expectWindingMatchesNormals(g, "sphere mesh");
}

/// Distance from p to the closed or open polyline P.
double distanceToPolyline(const MatX3& P, bool closed, const Vec3& p) {
  double best = 1e300;
  const Eigen::Index n = P.rows();
  for (Eigen::Index i = 0; i + 1 < n + (closed ? 1 : 0); ++i) {
    const Vec3 a = P.row(i), b = P.row((i + 1) % n);
    const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + t * (b - a) - p).norm());
  }
  return best;
}

TEST(RenderGeometry, TubeKeepsItsRadiusThroughSharpCorners) {
  // A square loop in a tilted plane plus an open zig-zag: right-angle and sharper turns.
  MatX3 square(4, 3);
  square << 0, 0, 0, 1, 0, 0.3, 1, 1, 0.3, 0, 1, 0;
  MatX3 zigzag(5, 3);
  zigzag << 0, 0, 0, 1, 0, 0, 1.2, 0.5, 0, 2, 0.6, 0.1, 2.2, 1.5, 0.4;
  const double r = 0.05;
  for (const auto& [P, closed] : {std::pair{square, true}, std::pair{zigzag, false}}) {
    GeometryBuffer g;
    appendTube(P, r, closed, 16, &g);
    expectWindingMatchesNormals(g, closed ? "square tube" : "zig-zag tube");
    // Triangle centroids sit near the tube surface: a twisted ring connection would pull them
    // towards the axis, a bad mitre would push them far out.
    for (size_t t = 0; t < g.indices.size(); t += 3) {
      const Vec3 c = (position(g, g.indices[t]) + position(g, g.indices[t + 1]) +
                      position(g, g.indices[t + 2])) /
                     3.0;
      const double d = distanceToPolyline(P, closed, c);
      EXPECT_GT(d, 0.9 * r) << "triangle " << t / 3;
      EXPECT_LT(d, 1.6 * r) << "triangle " << t / 3;
    }
  }
}

TEST(RenderGeometry, PolygonFanCoversThePolygon) {
  MatX3 hexagon(6, 3);
  for (int i = 0; i < 6; ++i) hexagon.row(i) << std::cos(i * M_PI / 3), std::sin(i * M_PI / 3), 0.0;
  GeometryBuffer g;
  appendPolygonFan(hexagon, 0.01, &g);
  double area = 0.0;
  for (size_t t = 0; t < g.indices.size(); t += 3) {
    const Vec3 a = position(g, g.indices[t]), b = position(g, g.indices[t + 1]),
               c = position(g, g.indices[t + 2]);
    area += 0.5 * (b - a).cross(c - a).z();
    EXPECT_NEAR(a.z(), 0.01, 1e-7);
  }
  EXPECT_NEAR(area, 1.5 * std::sqrt(3.0), 1e-5);  // counter-clockwise: positive
  expectWindingMatchesNormals(g, "hexagon");
}

TEST(RenderGeometry, SegmentTransformMapsTheUnitCylinder) {
  const Vec3 p0(0.1, 0.2, 0.3), p1(0.5, -0.2, 0.9);
  const Mat4 M = segmentTransform(p0, p1, 0.04);
  EXPECT_TRUE((M * Vec4(0, 0, 0, 1)).head<3>().isApprox(p0));
  EXPECT_TRUE((M * Vec4(0, 0, 1, 1)).head<3>().isApprox(p1));
  for (double a = 0; a < 6.28; a += 0.5) {
    const Vec3 q = (M * Vec4(std::cos(a), std::sin(a), 0.5, 1)).head<3>();
    EXPECT_NEAR(
        distanceToPolyline((MatX3(2, 3) << p0.transpose(), p1.transpose()).finished(), false, q),
        0.04, 1e-12);
  }
}

}  // namespace
}  // namespace skinbot::report::render
