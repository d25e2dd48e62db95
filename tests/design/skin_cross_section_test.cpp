// Plane cuts through the skin shell (design/skin_cross_section.h).
#include "design/skin_cross_section.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <numbers>

#include "core/error.h"
#include "mesh/remesh_implicit.h"

using namespace skinbot;

namespace {

struct SphereShell {
  double R = 0.05;
  design::SkinSpec skin;
  design::SkinShell shell;
};

SphereShell sphereShell() {
  SphereShell s;
  mesh::ImplicitShape ball;
  mesh::Primitive p;
  p.type = mesh::Primitive::Type::kCapsule;
  p.a = p.b = Vec3::Zero();
  p.radius_a = p.radius_b = s.R;
  ball.primitives.push_back(p);
  ball.blend_radius_m = 0;
  mesh::RemeshOptions o;
  o.target_edge_length_m = 0.005;
  s.shell = design::buildSkinShell(mesh::remeshImplicit(ball, o), ball, s.skin, -1.0);
  return s;
}

}  // namespace

TEST(SkinCrossSection, SphereShellCutIsAnAnnulusOfTheRightRadiiAndArea) {
  const SphereShell s = sphereShell();
  const double t = s.skin.thickness_m;
  for (double h : {0.0, 0.02}) {
    const Vec3 n = Vec3(1, 2, 3).normalized();
    const design::CrossSection cs = design::crossSection(s.shell, h * n, 5.0 * n);
    EXPECT_NEAR(cs.normal_W.norm(), 1.0, 1e-12);
    EXPECT_NEAR(cs.u_W.cross(cs.v_W).dot(cs.normal_W), 1.0, 1e-12);
    // The plane at distance h cuts the ball R and the inner ball R - t in circles.
    const double ro = std::sqrt(s.R * s.R - h * h), ri = std::sqrt(std::pow(s.R - t, 2) - h * h);
    const double exact = std::numbers::pi * (ro * ro - ri * ri);
    EXPECT_NEAR(cs.area_m2 / exact, 1.0, 0.03) << "h = " << h;
    ASSERT_GT(cs.polygons.size(), 50u);
    // The centre of the annulus is the foot of the plane on the sphere's centre: (0, 0) in
    // plane coordinates, since the plane point is that foot.
    double lo = 1e9, hi = 0;
    for (const design::CrossSectionPolygon& p : cs.polygons) {
      EXPECT_GT(p.area_m2, 0) << "polygon of tet " << p.tet << " is not counter-clockwise";
      EXPECT_TRUE(p.points.size() == 3 || p.points.size() == 4);
      EXPECT_NEAR(p.thickness_m, t, 1e-9);
      for (const Vec2& q : p.points) lo = std::min(lo, q.norm()), hi = std::max(hi, q.norm());
    }
    EXPECT_LE(hi, ro + 1e-9);
    EXPECT_GT(hi, 0.98 * ro);
    EXPECT_LT(lo, ri * 1.02);
    EXPECT_GT(lo, ri * 0.97);
    // Outlines: closed rings (as many segments as each ring has crossings), on the circles.
    ASSERT_GT(cs.outer_segments.size(), 20u);
    ASSERT_GT(cs.inner_segments.size(), 20u);
    for (const auto& seg : cs.outer_segments)
      for (const Vec2& q : seg) EXPECT_NEAR(q.norm(), ro, 0.03 * ro);
    for (const auto& seg : cs.inner_segments)
      for (const Vec2& q : seg) EXPECT_NEAR(q.norm(), ri, 0.04 * ri);
  }
  // A plane that misses the sphere cuts nothing.
  const design::CrossSection none = design::crossSection(s.shell, Vec3(0, 0, 0.2), Vec3::UnitZ());
  EXPECT_TRUE(none.polygons.empty());
  EXPECT_EQ(none.area_m2, 0.0);
  EXPECT_THROW(design::crossSection(s.shell, Vec3::Zero(), Vec3::Zero()), Error);
}
