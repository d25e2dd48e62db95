// Isotropic remeshing of implicit shapes (mesh/remesh_implicit.h): watertight, on the
// level set, near the target edge length, good angles, flat soles kept flat.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <numbers>

#include "core/error.h"
#include "design/body_shape.h"
#include "design/robot_spec.h"
#include "mesh/mesh_check.h"
#include "mesh/remesh_implicit.h"

using namespace skinbot;
namespace fs = std::filesystem;

namespace {

mesh::ImplicitShape sphere(double r) {
  mesh::ImplicitShape s;
  mesh::Primitive p;
  p.type = mesh::Primitive::Type::kCapsule;
  p.name = "ball";
  p.a = p.b = Vec3(0.01, -0.02, 0.03);
  p.radius_a = p.radius_b = r;
  s.primitives.push_back(p);
  s.blend_radius_m = 0;
  return s;
}

/// A lying capsule cut flat at z = 0: a foot with a sole.
mesh::ImplicitShape footCapsule() {
  mesh::ImplicitShape s;
  mesh::Primitive p;
  p.type = mesh::Primitive::Type::kCapsule;
  p.name = "foot";
  p.a = Vec3(-0.03, 0, 0.01);
  p.b = Vec3(0.03, 0, 0.01);
  p.radius_a = p.radius_b = 0.025;
  s.primitives.push_back(p);
  s.floor_z_m = 0.0;
  return s;
}

void expectOnLevelSet(const TriMesh& m, const mesh::ImplicitShape& s, double tol) {
  double worst = 0;
  for (int v = 0; v < m.numVertices(); ++v)
    worst = std::max(worst, std::abs(s.eval(m.V.row(v).transpose())));
  EXPECT_LT(worst, tol);
}

}  // namespace

TEST(SkinRemesh, SphereIsWatertightOnTheSurfaceAndNearTheTargetEdge) {
  const mesh::ImplicitShape s = sphere(0.05);
  mesh::RemeshOptions opt;
  opt.target_edge_length_m = 0.008;
  mesh::RemeshReport rep;
  const TriMesh m = mesh::remeshImplicit(s, opt, &rep);
  const mesh::MeshReport chk = mesh::checkMesh(m);
  EXPECT_TRUE(chk.watertight()) << ::testing::PrintToString(chk.problems());
  EXPECT_EQ(chk.euler_characteristic, 2);
  EXPECT_EQ(chk.components, 1);
  expectOnLevelSet(m, s, 1e-6);
  const double area = 4 * std::numbers::pi * 0.05 * 0.05;
  EXPECT_NEAR(chk.area_m2 / area, 1.0, 0.02);
  EXPECT_NEAR(rep.quality.mean_edge_m / opt.target_edge_length_m, 1.0, 0.15);
  EXPECT_GT(rep.quality.min_angle_deg, 25.0);
  EXPECT_GT(rep.quality.mean_min_angle_deg, 45.0);
  int hist = 0;
  for (int h : rep.quality.min_angle_histogram) hist += h;
  EXPECT_EQ(hist, m.numFaces());
  // The vertex count follows the edge-length formula within 15%.
  EXPECT_NEAR(mesh::edgeLengthForVertexCount(area, m.numVertices()) / opt.target_edge_length_m, 1.0,
              0.15);
}

TEST(SkinRemesh, FlatSoleStaysFlatAndTheRimIsACrease) {
  const mesh::ImplicitShape s = footCapsule();
  mesh::RemeshOptions opt;
  opt.target_edge_length_m = 0.006;
  mesh::RemeshReport rep;
  const TriMesh m = mesh::remeshImplicit(s, opt, &rep);
  const mesh::MeshReport chk = mesh::checkMesh(m);
  ASSERT_TRUE(chk.watertight()) << ::testing::PrintToString(chk.problems());
  expectOnLevelSet(m, s, 1e-6);
  EXPECT_GE(chk.bbox_min.z(), -1e-12);
  // Sole: a stadium of half-width sqrt(r^2 - h^2) around the segment at height h = 1 cm.
  const double w = std::sqrt(0.025 * 0.025 - 0.01 * 0.01);
  const double sole_area = 0.06 * 2 * w + std::numbers::pi * w * w;
  double flat_area = 0;
  for (int f = 0; f < m.numFaces(); ++f) {
    const Vec3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    if (std::max({a.z(), b.z(), c.z()}) < 1e-9) flat_area += 0.5 * (b - a).cross(c - a).norm();
  }
  EXPECT_NEAR(flat_area / sole_area, 1.0, 0.06);
  // Rim vertices lie on the circle of the capsule at z = 0.
  EXPECT_GT(rep.crease_vertices, 20);
  EXPECT_GT(rep.quality.min_angle_deg, 15.0);
}

TEST(SkinRemesh, BeetleBodyAtACoarserEdgeIsWatertightAndDeterministic) {
  const design::RobotSpec r =
      design::loadRobot(fs::path(SKINBOT_SOURCE_DIR) / "robots" / "beetle" / "robot.toml", false);
  const design::BodyShape shape = design::loadBodyShape(*r.body.shape, r);
  mesh::RemeshOptions opt;
  opt.target_edge_length_m = 0.009;
  mesh::RemeshReport rep;
  const TriMesh m = mesh::remeshImplicit(shape.shape, opt, &rep);
  const mesh::MeshReport chk = mesh::checkMesh(m);
  ASSERT_TRUE(chk.watertight()) << ::testing::PrintToString(chk.problems());
  EXPECT_EQ(chk.euler_characteristic, 2);
  expectOnLevelSet(m, shape.shape, 2e-5);
  EXPECT_NEAR(rep.quality.mean_edge_m / opt.target_edge_length_m, 1.0, 0.15);
  EXPECT_GT(rep.quality.min_angle_deg, 10.0);
  EXPECT_GT(rep.quality.mean_min_angle_deg, 40.0);
  std::printf("beetle remesh: %d -> %d vertices, min angle %.1f deg, mean min %.1f, hist",
              rep.initial_vertices, m.numVertices(), rep.quality.min_angle_deg,
              rep.quality.mean_min_angle_deg);
  for (int h : rep.quality.min_angle_histogram) std::printf(" %d", h);
  std::printf(", crease %d\n", rep.crease_vertices);
  const TriMesh again = mesh::remeshImplicit(shape.shape, opt);
  EXPECT_EQ(again.V, m.V);
  EXPECT_EQ(again.F, m.F);
}

TEST(SkinRemesh, TargetVertexCountIsMetWithinAFewPercent) {
  const mesh::ImplicitShape s = sphere(0.05);
  mesh::RemeshOptions opt;
  opt.target_edge_length_m = 0.013;  // 50% off the edge length that gives 1500 vertices
  opt.target_vertices = 1500;
  mesh::RemeshReport rep;
  const TriMesh m = mesh::remeshImplicit(s, opt, &rep);
  EXPECT_NEAR(m.numVertices() / 1500.0, 1.0, 0.05);
  EXPECT_LT(rep.edge_length_m, 0.01);
  EXPECT_TRUE(mesh::checkMesh(m).watertight());
}

TEST(SkinRemesh, RejectsBadOptions) {
  mesh::RemeshOptions opt;
  opt.target_edge_length_m = 0;
  EXPECT_THROW(mesh::remeshImplicit(sphere(0.05), opt), Error);
  EXPECT_THROW(mesh::edgeLengthForVertexCount(1.0, 0), Error);
}
