// Dilation of a closed surface: the level set of the distance to its solid.
#include "mesh/surface_dilation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "mesh/mesh_check.h"
#include "mesh/mesh_distance.h"
#include "mesh/mesh_primitives.h"
#include "mesh/surface_smoothing.h"

namespace skinbot::mesh {
namespace {

TEST(DilateSurface, CubeGrowsByTheSteinerFormula) {
  const double a = 0.1, r = 0.01;
  const TriMesh cube = makeBox(Vec3::Constant(a));
  DilationReport rep;
  const TriMesh d = dilateSurface(cube, r, 0.5 * r, &rep);
  const MeshReport chk = checkMesh(d);
  ASSERT_TRUE(chk.watertight());
  EXPECT_EQ(chk.components, 1);
  // Minkowski sum of a cube and a ball: a^3 + 6 a^2 r + 3 pi a r^2 + 4/3 pi r^3.
  const double pi = std::numbers::pi;
  const double v = a * a * a + 6 * a * a * r + 3 * pi * a * r * r + 4.0 / 3.0 * pi * r * r * r;
  EXPECT_NEAR(chk.signed_volume_m3, v, 0.01 * v);
  // Every vertex lies at distance r from the cube (to a fraction of the grid spacing).
  const MeshDistance dist(cube);
  for (int i = 0; i < d.numVertices(); ++i)
    EXPECT_NEAR(dist.distance(d.V.row(i).transpose()), r, 0.05 * r) << i;
  EXPECT_GT(rep.grid_nodes, 0);
  // The coarse-grid bound spared some exact queries (cells far from the cube).
  EXPECT_LT(rep.distance_queries, rep.grid_nodes);
}

TEST(DilateSurface, ThinSheetGetsTwiceTheDistanceAndNoKnifeEdge) {
  // A 1 mm sheet: its rim has no inward offset direction at any thickness.
  const TriMesh sheet = makeBox(Vec3(0.08, 0.08, 0.001));
  const double r = 0.003;
  const TriMesh d = dilateSurface(sheet, r, 0.5 * r);
  const MeshReport chk = checkMesh(d);
  ASSERT_TRUE(chk.watertight());
  const double dz = d.V.col(2).maxCoeff() - d.V.col(2).minCoeff();
  EXPECT_NEAR(dz, 0.001 + 2 * r, 0.1 * r);
  // Every vertex of the dilated sheet can be offset inward.
  TriMesh copy = d;
  EXPECT_EQ(relaxInvisibleVertices(copy, 0.3, 0).invisible_initial, 0);
}

TEST(DilateSurface, RejectsBadArguments) {
  const TriMesh cube = makeBox(Vec3::Constant(0.1));
  EXPECT_THROW(dilateSurface(cube, 0.0, 0.001), Error);
  EXPECT_THROW(dilateSurface(cube, 0.01, 0.02), Error);  // cell > 1.5 delta: the fill leaks
  EXPECT_THROW(dilateSurface(TriMesh{}, 0.01, 0.005), Error);
}

}  // namespace
}  // namespace skinbot::mesh
