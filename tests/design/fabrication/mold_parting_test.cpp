// Where a skin mold is split (src/design/fabrication/mold_parting.cpp): the parting offset
// clear of vertices and of self-intersection bands, and the bands themselves.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <vector>

#include "design/fabrication/mold_parting.h"
#include "mesh/mesh_primitives.h"

namespace {

using namespace skinbot;
using skinbot::design::fabrication::partingOffset;
using skinbot::design::fabrication::selfIntersectionBands;

/// A mesh of bare vertices at these x (only the vertices matter to partingOffset).
TriMesh verticesAtX(const std::vector<double>& xs) {
  TriMesh m;
  m.V = MatX3::Zero(static_cast<Eigen::Index>(xs.size()), 3);
  for (size_t i = 0; i < xs.size(); ++i) m.V(static_cast<Eigen::Index>(i), 0) = xs[i];
  return m;
}

}  // namespace

TEST(MoldParting, OffsetKeepsClearOfVerticesAndOfAvoidedBands) {
  const TriMesh m = verticesAtX({0.0, 0.01, 0.02, 0.05});
  const std::vector<const TriMesh*> ms = {&m};
  // Free where it is wanted: unchanged.
  EXPECT_DOUBLE_EQ(partingOffset(ms, 0, 0.029, 0.001, {}), 0.029);
  // Next to a vertex: moved to the clearance.
  EXPECT_NEAR(partingOffset(ms, 0, 0.0205, 0.001, {}), 0.021, 1e-15);
  // Inside a band where a solid crosses itself: just beside the band (2 clearances), on the
  // nearer side (0.023 is 6 mm from 0.029, 0.037 is 8 mm).
  EXPECT_NEAR(partingOffset(ms, 0, 0.029, 0.001, {{0.025, 0.035}}), 0.023, 1e-15);
  // A band that covers a whole gap sends the plane to the next gap.
  const double x = partingOffset(ms, 0, 0.029, 0.001, {{0.015, 0.06}});
  EXPECT_TRUE(x < 0.015 - 0.001 && (x >= 0.011 - 1e-15 && x <= 0.019 + 1e-15)) << x;
}

TEST(MoldParting, SelfIntersectionBandsLieWhereTheSolidCrossesItself) {
  // Two 20 mm cubes in one mesh, the second turned 0.3 rad about z and moved 5 mm along x.
  const TriMesh a = mesh::makeBox(Vec3(0.02, 0.02, 0.02));
  TriMesh b = a;
  const Mat3 R = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix();
  for (int i = 0; i < b.numVertices(); ++i)
    b.V.row(i) = (R * b.V.row(i).transpose() + Vec3(0.005, 0, 0)).transpose();
  const TriMesh both = mesh::concatenateMeshes(a, b);
  const auto bands = selfIntersectionBands(both, 0);
  ASSERT_FALSE(bands.empty());
  double prev_end = -1;
  for (const auto& [lo, hi] : bands) {
    EXPECT_LE(lo, hi);
    EXPECT_GT(lo, prev_end) << "bands are joined where they overlap, ascending";
    prev_end = hi;
    EXPECT_GE(lo, -0.0201);
    EXPECT_LE(hi, 0.0201);
  }
  EXPECT_TRUE(selfIntersectionBands(mesh::makeSphere(0.01, 12, 6), 0).empty());
}
