// Smoothing before the skin is thickened: visible offset directions, spike relaxation and
// Taubin smoothing.
#include "mesh/surface_smoothing.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "mesh/mesh_check.h"
#include "mesh/mesh_primitives.h"

namespace skinbot::mesh {
namespace {

TEST(VisibleDirection, TiltsTowardsTheFacesItDoesNotSee) {
  // The three faces at a cube corner, and a start direction that sees only one of them.
  const std::vector<Vec3> n = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  double min_dot = 0;
  const Vec3 d = visibleDirection(n, Vec3(1, -0.2, -0.2).normalized(), 0.3, &min_dot);
  EXPECT_NEAR(d.norm(), 1.0, 1e-12);
  EXPECT_GE(min_dot, 0.3);
  for (const Vec3& f : n) EXPECT_GE(d.dot(f), 0.3 - 1e-12);
  // Opposite faces (a knife edge) cannot both be seen: min_dot says so.
  const std::vector<Vec3> knife = {Vec3::UnitX(), -Vec3::UnitX()};
  visibleDirection(knife, Vec3::UnitX(), 0.3, &min_dot);
  EXPECT_LT(min_dot, 0.3);
}

TEST(RelaxInvisibleVertices, PullsInASpikeAndLeavesTheRestAlone) {
  TriMesh m = makeSphere(0.05, 24, 12);
  ASSERT_TRUE(checkMesh(m).watertight());
  TriMesh ref = m;
  // Lift one equator vertex far out: its faces turn almost parallel to the spike.
  int spike = 0;
  for (int v = 0; v < m.numVertices(); ++v)
    if (std::abs(m.V(v, 2)) < std::abs(m.V(spike, 2))) spike = v;
  m.V.row(spike) *= 4.0;
  const TriMesh before = m;
  const VisibilityRelaxReport r = relaxInvisibleVertices(m, 0.3, 40);
  EXPECT_GE(r.invisible_initial, 1);
  EXPECT_EQ(r.invisible_final, 0);
  EXPECT_GE(r.relaxed_vertices, 1);
  EXPECT_GT(r.max_move_m, 0.05);  // the spike came most of the way back
  EXPECT_LT(m.V.row(spike).norm(), 0.1);
  // Connectivity is unchanged and the mesh is still closed and outward.
  EXPECT_EQ(m.F, before.F);
  EXPECT_TRUE(checkMesh(m).watertight());
  // Vertices that were visible and are not next to the spike did not move.
  int unmoved = 0;
  for (int v = 0; v < m.numVertices(); ++v)
    if ((m.V.row(v) - before.V.row(v)).norm() == 0) ++unmoved;
  EXPECT_GE(unmoved, m.numVertices() - r.relaxed_vertices);
  EXPECT_LE(r.relaxed_vertices, 8);
  // A smooth sphere needs nothing.
  const VisibilityRelaxReport none = relaxInvisibleVertices(ref, 0.3, 40);
  EXPECT_EQ(none.invisible_initial, 0);
  EXPECT_EQ(none.relaxed_vertices, 0);
}

TEST(TaubinSmooth, KeepsASphereItsSizeAndSmoothsNoise) {
  TriMesh m = makeSphere(0.05, 32, 16);
  // Deterministic radial noise of +-1 mm.
  for (int v = 0; v < m.numVertices(); ++v)
    m.V.row(v) *= 1.0 + 0.02 * std::sin(12.9898 * v);
  // RMS deviation of the vertex radii from their mean, and the mean.
  auto stats = [](const TriMesh& s) {
    double mean = 0, sq = 0;
    for (int v = 0; v < s.numVertices(); ++v) mean += s.V.row(v).norm();
    mean /= s.numVertices();
    for (int v = 0; v < s.numVertices(); ++v) sq += std::pow(s.V.row(v).norm() - mean, 2);
    return std::array<double, 2>{std::sqrt(sq / s.numVertices()), mean};
  };
  const auto a = stats(m);
  taubinSmooth(m, 10);
  const auto b = stats(m);
  EXPECT_LT(b[0], 0.75 * a[0]);  // noise reduced (uniform weights on a UV sphere: poles differ)
  EXPECT_NEAR(b[1], a[1], 0.01 * a[1]);       // no shrinking beyond 1 %
  EXPECT_TRUE(checkMesh(m).watertight());
}

}  // namespace
}  // namespace skinbot::mesh
