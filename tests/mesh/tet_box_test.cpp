// Tests of src/mesh/tet_box (kept with the FEM tests that use these meshes).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "core/error.h"
#include "mesh/tet_box.h"
#include "physics/fem/tet_elements.h"

using namespace skinbot;

namespace {

using Face = std::array<int, 3>;

/// How many tets use each (sorted) triangle face.
std::map<Face, int> faceCounts(const TetMesh& m) {
  static const int faces[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  std::map<Face, int> count;
  for (int t = 0; t < m.numTets(); ++t) {
    for (const auto& f : faces) {
      Face key{m.T(t, f[0]), m.T(t, f[1]), m.T(t, f[2])};
      std::sort(key.begin(), key.end());
      ++count[key];
    }
  }
  return count;
}

void expectPositiveAndConforming(const TetMesh& m, int expected_boundary_faces) {
  const auto el = physics::fem::precomputeTetElements(m);  // throws on a bad orientation
  EXPECT_GT(el.rest_volume.minCoeff(), 0.0);
  int boundary = 0;
  for (const auto& [face, n] : faceCounts(m)) {
    ASSERT_LE(n, 2) << "a face shared by more than two tets";
    if (n == 1) ++boundary;
  }
  EXPECT_EQ(boundary, expected_boundary_faces) << "non-conforming faces appear as boundary";
}

}  // namespace

TEST(TetBox, BothSplitsArePositiveConformingAndFillTheBox) {
  const Vec3 lo(-0.1, 0.0, 0.2), hi(0.3, 0.1, 0.35);
  const int nx = 4, ny = 3, nz = 2;
  for (auto split : {mesh::CubeSplit::kFiveTets, mesh::CubeSplit::kSixTets}) {
    const TetMesh m = mesh::makeTetBox(lo, hi, nx, ny, nz, split);
    EXPECT_EQ(m.numVertices(), (nx + 1) * (ny + 1) * (nz + 1));
    EXPECT_EQ(m.numTets(), nx * ny * nz * (split == mesh::CubeSplit::kSixTets ? 6 : 5));
    expectPositiveAndConforming(m, 4 * (nx * ny + ny * nz + nx * nz));
    const double volume = physics::fem::precomputeTetElements(m).rest_volume.sum();
    EXPECT_NEAR(volume, (hi - lo).prod(), 1e-12);
    EXPECT_TRUE((m.V.colwise().minCoeff().transpose() - lo).isZero(1e-15));
    EXPECT_TRUE((m.V.colwise().maxCoeff().transpose() - hi).isZero(1e-15));
    // Boundary faces lie on the box surface.
    for (const auto& [face, n] : faceCounts(m)) {
      if (n != 1) continue;
      bool on_side = false;
      for (int c = 0; c < 3; ++c) {
        for (double side : {lo(c), hi(c)}) {
          bool all = true;
          for (int v : face) all = all && std::abs(m.V(v, c) - side) < 1e-12;
          on_side = on_side || all;
        }
      }
      EXPECT_TRUE(on_side);
    }
  }
}

TEST(TetBox, SleeveIsPositiveConformingWithPolygonalVolume) {
  const double r = 0.02, R = 0.03, L = 0.1;
  const int S = 16, layers = 2, stations = 5;
  const TetMesh m = mesh::makeTetSleeve(r, R, L, S, layers, stations);
  EXPECT_EQ(m.numVertices(), (layers + 1) * S * (stations + 1));
  EXPECT_EQ(m.numTets(), 6 * S * layers * stations);
  // Boundary: inner and outer walls, and the two annular ends (2 triangles per quad).
  expectPositiveAndConforming(m, 2 * (2 * S * stations + 2 * S * layers));
  const double pi = std::acos(-1.0);
  const double polygon_annulus = 0.5 * S * std::sin(2 * pi / S) * (R * R - r * r);
  const double volume = physics::fem::precomputeTetElements(m).rest_volume.sum();
  EXPECT_NEAR(volume, polygon_annulus * L, 1e-12);
  for (int v = 0; v < m.numVertices(); ++v) {
    const double rho = std::hypot(m.V(v, 0), m.V(v, 1));
    EXPECT_GE(rho, r - 1e-12);
    EXPECT_LE(rho, R + 1e-12);
  }
}

TEST(TetBox, RejectsBadArguments) {
  EXPECT_THROW(mesh::makeTetBox(Vec3::Zero(), Vec3::Ones(), 0, 1, 1), Error);
  EXPECT_THROW(mesh::makeTetBox(Vec3::Ones(), Vec3::Zero(), 1, 1, 1), Error);
  EXPECT_THROW(mesh::makeTetSleeve(0.03, 0.02, 0.1, 16, 1, 1), Error);
  EXPECT_THROW(mesh::makeTetSleeve(0.01, 0.02, 0.1, 4, 1, 1), Error);
}
