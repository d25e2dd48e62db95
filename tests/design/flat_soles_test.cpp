#include "design/flat_soles.h"

#include <gtest/gtest.h>

#include "design/sole_patches.h"
#include "mesh/mesh_check.h"
#include "mesh/mesh_primitives.h"

namespace flat_soles_test {

using namespace skinbot;

/// A torso and four one-link legs whose tips are at (+-0.2, +-0.1, 0) m; feet are the legs.
design::RobotSpec fourFeet() {
  design::RobotSpec r;
  r.name = "test";
  design::SkeletonLink torso;
  torso.name = "torso";
  torso.kind = "torso";
  r.links.push_back(torso);
  const char* names[4] = {"front_left", "front_right", "rear_left", "rear_right"};
  for (int q = 0; q < 4; ++q) {
    design::SkeletonLink l;
    l.name = std::string(names[q]) + "_foot";
    l.leg = names[q];
    l.kind = "leg";
    l.parent = 0;
    l.p_WJ = Vec3(q < 2 ? 0.2 : -0.2, q % 2 == 0 ? 0.1 : -0.1, 0.1);
    l.direction_W = -Vec3::UnitZ();
    l.length_m = 0.1;
    r.links.push_back(l);
  }
  return r;
}

/// Four spheres of radius 30 mm touching z = 0 under the foot tips (rounded feet): closed,
/// separate, coarse (about 2 cm edges).
TriMesh roundFeet() {
  TriMesh m;
  for (int q = 0; q < 4; ++q) {
    const Vec3 c(q < 2 ? 0.2 : -0.2, q % 2 == 0 ? 0.1 : -0.1, 0.03);
    const TriMesh s = mesh::makeSphere(0.03, 10, 6, mesh::frameWithZAxis(c, Vec3::UnitZ()));
    m = q == 0 ? s : mesh::concatenateMeshes(m, s);
  }
  return m;
}

TEST(FlatSoles, RoundFeetHaveNoSolePatchesUntilCut) {
  const design::RobotSpec robot = fourFeet();
  const TriMesh before = roundFeet();
  EXPECT_THROW(design::findSolePatches(before, robot), Error);  // one pole vertex per foot
  TriMesh m = before;
  const design::FlatSoleReport rep = design::makeFlatSoles(m, robot);
  ASSERT_EQ(rep.feet.size(), 4u);
  for (const auto& f : rep.feet) {
    SCOPED_TRACE(f.foot);
    EXPECT_GT(f.cut_depth_m, 0.0);
    EXPECT_LE(f.cut_depth_m, design::FlatSoleOptions{}.max_depth_m);
    EXPECT_GT(f.pressed_vertices, 0);
    EXPECT_GT(f.sole_area_m2, 0.0);
  }
  EXPECT_EQ(rep.lines().size(), 4u);
  // Still closed, nothing below the ground, every foot has its 5 patches.
  const mesh::MeshReport c = mesh::checkMesh(m);
  EXPECT_EQ(c.boundary_edges, 0);
  EXPECT_EQ(c.nonmanifold_edges, 0);
  EXPECT_GE(m.V.col(2).minCoeff(), 0.0);
  const auto patches = design::findSolePatches(m, robot);
  ASSERT_EQ(patches.size(), 20u);
  for (const auto& p : patches) {
    EXPECT_GE(static_cast<int>(p.vertices.size()), design::FlatSoleOptions{}.min_patch_vertices);
    EXPECT_GT(p.area_m2, 0.0);
  }
  // Only the bottoms moved: vertices above the deepest cut are where they were.
  for (int v = 0; v < before.numVertices(); ++v)
    if (before.V(v, 2) > design::FlatSoleOptions{}.max_depth_m)
      EXPECT_EQ(m.V.row(v), before.V.row(v));
}

TEST(FlatSoles, FlatFeetAreLeftAlone) {
  const design::RobotSpec robot = fourFeet();
  TriMesh m;
  for (int q = 0; q < 4; ++q) {
    // 60 mm cubes, 10 x 10 grid on each side: a big flat sole already.
    const Vec3 c(q < 2 ? 0.2 : -0.2, q % 2 == 0 ? 0.1 : -0.1, 0.03);
    TriMesh b = mesh::makeBox(Vec3::Constant(0.06), mesh::frameWithZAxis(c, Vec3::UnitZ()));
    for (int k = 0; k < 3; ++k)
      design::refineFaces(b, [&] {
        std::vector<int> all(static_cast<size_t>(b.numFaces()));
        for (int f = 0; f < b.numFaces(); ++f) all[static_cast<size_t>(f)] = f;
        return all;
      }());
    m = q == 0 ? b : mesh::concatenateMeshes(m, b);
  }
  const TriMesh before = m;
  const design::FlatSoleReport rep = design::makeFlatSoles(m, robot);
  for (const auto& f : rep.feet) {
    EXPECT_EQ(f.cut_depth_m, 0.0) << f.foot;
    EXPECT_EQ(f.refinements, 0) << f.foot;
  }
  EXPECT_TRUE(rep.lines().empty());
  EXPECT_EQ(m.V, before.V);
}

TEST(FlatSoles, RefineFacesKeepsTheSurface) {
  TriMesh box = mesh::makeBox(Vec3(0.1, 0.2, 0.3));
  const mesh::MeshReport b = mesh::checkMesh(box);
  const int nf = box.numFaces();
  design::refineFaces(box, {0});
  const mesh::MeshReport a = mesh::checkMesh(box);
  // One red face (4) and its three neighbours split in two (+3): 12 + 3 + 3 = 18.
  EXPECT_EQ(box.numFaces(), nf + 3 + 3);
  EXPECT_EQ(a.boundary_edges, 0);
  EXPECT_EQ(a.nonmanifold_edges, 0);
  EXPECT_NEAR(a.area_m2, b.area_m2, 1e-12);
  EXPECT_NEAR(a.signed_volume_m3, b.signed_volume_m3, 1e-12);
  EXPECT_THROW(design::refineFaces(box, {box.numFaces()}), Error);
}

}  // namespace flat_soles_test
