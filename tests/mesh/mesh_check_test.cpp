#include "mesh/mesh_check.h"

#include <gtest/gtest.h>

#include "mesh/implicit_shape.h"
#include "mesh/mesh_implicit.h"

using namespace skinbot;

namespace {
TriMesh tetrahedron() {
  TriMesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  m.F.resize(4, 3);
  m.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  return m;
}
}  // namespace

TEST(MeshCheck, ClosedTetrahedronIsWatertight) {
  const auto r = mesh::checkMesh(tetrahedron());
  EXPECT_TRUE(r.watertight()) << ::testing::PrintToString(r.problems());
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_NEAR(r.signed_volume_m3, 1.0 / 6.0, 1e-15);
  EXPECT_EQ(r.components, 1);
}

TEST(MeshCheck, DetectsHoleFlipAndNonManifoldEdge) {
  TriMesh open = tetrahedron();
  open.F.conservativeResize(3, 3);
  auto r = mesh::checkMesh(open);
  EXPECT_EQ(r.boundary_edges, 3);
  EXPECT_FALSE(r.watertight());
  EXPECT_NE(r.problems()[0].find("open boundary of 3 edges"), std::string::npos);

  TriMesh flipped = tetrahedron();
  std::swap(flipped.F(0, 1), flipped.F(0, 2));
  r = mesh::checkMesh(flipped);
  EXPECT_EQ(r.misoriented_edges, 3);

  TriMesh inward = tetrahedron();
  for (int f = 0; f < 4; ++f) std::swap(inward.F(f, 1), inward.F(f, 2));
  r = mesh::checkMesh(inward);
  EXPECT_TRUE(r.oriented());
  EXPECT_LT(r.signed_volume_m3, 0);
  EXPECT_FALSE(r.watertight());

  TriMesh fin = tetrahedron();  // a fourth face on edge (0, 1)
  fin.V.conservativeResize(5, 3);
  fin.V.row(4) << 0.5, -1, 0;
  fin.F.conservativeResize(5, 3);
  fin.F.row(4) << 0, 1, 4;
  r = mesh::checkMesh(fin);
  EXPECT_EQ(r.nonmanifold_edges, 1);
}

TEST(MeshCheck, DetectsBowtieVertex) {
  // Two tetrahedra sharing only vertex 0: every edge is manifold, vertex 0 is not.
  TriMesh a = tetrahedron();
  TriMesh m;
  m.V.resize(7, 3);
  m.V.topRows(4) = a.V;
  m.V.row(4) << -1, 0, 0;
  m.V.row(5) << 0, -1, 0;
  m.V.row(6) << 0, 0, -1;
  m.F.resize(8, 3);
  m.F.topRows(4) = a.F;
  m.F.row(4) << 0, 4, 5;
  m.F.row(5) << 0, 6, 4;
  m.F.row(6) << 0, 5, 6;
  m.F.row(7) << 4, 6, 5;
  const auto r = mesh::checkMesh(m);
  EXPECT_EQ(r.nonmanifold_edges, 0);
  EXPECT_EQ(r.nonmanifold_vertices, 1);
}

TEST(ImplicitMesher, SphereIsWatertightWithTheRightAreaAndVolume) {
  mesh::ImplicitShape s;
  mesh::Primitive p;
  p.type = mesh::Primitive::Type::kEllipsoid;
  p.radii = Vec3::Constant(0.1);
  s.primitives.push_back(p);
  mesh::ImplicitMeshOptions o;
  o.cell_size_m = 0.01;
  const TriMesh m = mesh::meshImplicit(s, o);
  const auto r = mesh::checkMesh(m);
  EXPECT_TRUE(r.watertight()) << ::testing::PrintToString(r.problems());
  EXPECT_EQ(r.euler_characteristic, 2);
  const double pi = 3.14159265358979;
  EXPECT_NEAR(r.signed_volume_m3, 4.0 / 3.0 * pi * 1e-3, 0.02 * 4.0 / 3.0 * pi * 1e-3);
  EXPECT_NEAR(r.area_m2, 4 * pi * 0.01, 0.03 * 4 * pi * 0.01);
  // Every vertex lies on the sphere to a fraction of the cell size.
  for (int v = 0; v < m.numVertices(); ++v) EXPECT_NEAR(m.V.row(v).norm(), 0.1, 0.002);
}

TEST(ImplicitMesher, TwoSeparateBlobsGiveTwoComponentsAndBlendJoinsThem) {
  mesh::ImplicitShape s;
  mesh::Primitive a;
  a.radii = Vec3::Constant(0.05);
  mesh::Primitive b = a;
  b.center = Vec3(0.13, 0, 0);
  s.primitives = {a, b};
  s.blend_radius_m = 0.0;
  mesh::ImplicitMeshOptions o;
  o.cell_size_m = 0.008;
  EXPECT_EQ(mesh::checkMesh(mesh::meshImplicit(s, o)).components, 2);
  s.blend_radius_m = 0.1;  // smooth min lowers the midpoint by k/4 = 0.025 > the 0.015 gap
  const auto r = mesh::checkMesh(mesh::meshImplicit(s, o));
  EXPECT_EQ(r.components, 1);
  EXPECT_TRUE(r.watertight());
}

TEST(ImplicitMesher, FloorCutGivesAFlatBottom) {
  mesh::ImplicitShape s;
  mesh::Primitive p;
  p.radii = Vec3::Constant(0.1);
  p.center = Vec3(0, 0, 0.05);
  s.primitives.push_back(p);
  s.floor_z_m = 0.0;
  mesh::ImplicitMeshOptions o;
  o.cell_size_m = 0.01;
  const TriMesh m = mesh::meshImplicit(s, o);
  const auto r = mesh::checkMesh(m);
  EXPECT_TRUE(r.watertight());
  EXPECT_NEAR(r.bbox_min.z(), 0.0, 1e-3);
}
