#include "mesh/mesh_distance.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>

#include "core/error.h"
#include "io/mesh_io.h"
#include "mesh/mesh_check.h"
#include "mesh/mesh_repair.h"

using namespace skinbot;

namespace {

/// Icosphere of radius 1 (outward), `levels` midpoint subdivisions of an icosahedron.
TriMesh icosphere(int levels) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> V = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> F = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (Vec3& v : V) v.normalize();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      V.push_back((V[a] + V[b]).normalized());
      return mid[key] = static_cast<int>(V.size()) - 1;
    };
    std::vector<std::array<int, 3>> G;
    for (auto [a, b, c] : F) {
      const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      G.push_back({a, ab, ca}), G.push_back({b, bc, ab}), G.push_back({c, ca, bc}),
          G.push_back({ab, bc, ca});
    }
    F.swap(G);
  }
  TriMesh m;
  m.V.resize(static_cast<int>(V.size()), 3);
  for (size_t i = 0; i < V.size(); ++i) m.V.row(static_cast<int>(i)) = V[i].transpose();
  m.F.resize(static_cast<int>(F.size()), 3);
  for (size_t i = 0; i < F.size(); ++i) m.F.row(static_cast<int>(i)) << F[i][0], F[i][1], F[i][2];
  return m;
}

/// Unit cube [0,1]^3, two triangles per side.
TriMesh unitCube() {
  TriMesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.V.row(i) << (i & 1), (i >> 1) & 1, (i >> 2) & 1;
  m.F.resize(12, 3);
  m.F << 0, 2, 1, 1, 2, 3,  // z = 0
      4, 5, 6, 5, 7, 6,     // z = 1
      0, 1, 4, 1, 5, 4,     // y = 0
      2, 6, 3, 3, 6, 7,     // y = 1
      0, 4, 2, 2, 4, 6,     // x = 0
      1, 3, 5, 3, 7, 5;     // x = 1
  return m;
}

double cubeSdf(const Vec3& p) {
  const Vec3 q = (p - Vec3::Constant(0.5)).cwiseAbs() - Vec3::Constant(0.5);
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

MatX3 randomPoints(int n, double lo, double hi, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  MatX3 P(n, 3);
  for (int i = 0; i < n; ++i) P.row(i) << u(rng), u(rng), u(rng);
  return P;
}

}  // namespace

TEST(MeshDistance, CubeMatchesAnalyticSignedDistance) {
  const TriMesh cube = unitCube();
  ASSERT_TRUE(mesh::checkMesh(cube).watertight());
  const mesh::MeshDistance md(cube);
  MatX3 P = randomPoints(4000, -1, 2, 1);
  // Points near corners and edges, where the sign is hardest.
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> eps(-1e-3, 1e-3);
  for (int i = 0; i < 1000; ++i) {
    const int c = i % 8;
    P.row(i) << (c & 1) + eps(rng), ((c >> 1) & 1) + eps(rng), ((c >> 2) & 1) + eps(rng);
  }
  int inside = 0;
  for (int i = 0; i < P.rows(); ++i) {
    const Vec3 p = P.row(i).transpose();
    const double d = cubeSdf(p);
    EXPECT_NEAR(md.signedDistance(p), d, 1e-12) << p.transpose();
    EXPECT_EQ(md.inside(p), d < 0) << p.transpose();
    inside += d < 0;
  }
  EXPECT_GT(inside, 100);  // both sides are exercised
  EXPECT_LT(inside, P.rows() - 100);
}

TEST(MeshDistance, SphereWithinPolygonisationError) {
  const TriMesh s = icosphere(3);
  // The polyhedron lies between the spheres of radius r_in (closest face plane) and 1.
  double r_in = 1;
  for (int f = 0; f < s.numFaces(); ++f) {
    const Vec3 a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
    r_in = std::min(r_in, std::abs((b - a).cross(c - a).normalized().dot(a)));
  }
  ASSERT_LT(1 - r_in, 0.01);
  const mesh::MeshDistance md(s);
  const MatX3 P = randomPoints(3000, -2, 2, 3);
  for (int i = 0; i < P.rows(); ++i) {
    const Vec3 p = P.row(i).transpose();
    const double d = md.signedDistance(p);
    EXPECT_LE(d, p.norm() - r_in + 1e-12);
    EXPECT_GE(d, p.norm() - 1 - 1e-12);
    if (p.norm() < r_in - 1e-9) EXPECT_TRUE(md.inside(p));
    if (p.norm() > 1 + 1e-9) EXPECT_FALSE(md.inside(p));
  }
}

TEST(MeshDistance, ClosestPointLiesOnItsFace) {
  const TriMesh s = icosphere(2);
  const mesh::MeshDistance md(s);
  const MatX3 P = randomPoints(500, -1.5, 1.5, 4);
  for (int i = 0; i < P.rows(); ++i) {
    const Vec3 p = P.row(i).transpose();
    int f = -1;
    const Vec3 c = md.closestPoint(p, &f);
    ASSERT_GE(f, 0);
    ASSERT_LT(f, s.numFaces());
    EXPECT_NEAR((p - c).norm(), md.distance(p), 1e-12);
    // c is in the triangle: barycentric coordinates in [0, 1], on the plane.
    const Vec3 a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), d = s.V.row(s.F(f, 2));
    const Vec3 n = (b - a).cross(d - a);
    EXPECT_NEAR(n.normalized().dot(c - a), 0, 1e-12);
    const double A = n.norm();
    const double wa = (b - c).cross(d - c).dot(n) / (A * A),
                 wb = (d - c).cross(a - c).dot(n) / (A * A);
    EXPECT_GE(wa, -1e-9);
    EXPECT_GE(wb, -1e-9);
    EXPECT_GE(1 - wa - wb, -1e-9);
    // No vertex of the mesh is closer than the closest point.
    EXPECT_LE((p - c).norm(), (s.V.rowwise() - p.transpose()).rowwise().norm().minCoeff() + 1e-12);
  }
}

TEST(MeshDistance, BatchEqualsSingleForAnyThreadCount) {
  const mesh::MeshDistance md(icosphere(3));
  const MatX3 P = randomPoints(3000, -2, 2, 5);
  const VecX one = md.signedDistances(P, 1), two = md.signedDistances(P, 2),
             three = md.signedDistances(P, 3);
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, three);
  for (int i = 0; i < P.rows(); i += 97) EXPECT_EQ(one[i], md.signedDistance(P.row(i).transpose()));
}

TEST(MeshDistance, SignIsNegativeInsideWhateverTheFaceOrientation) {
  // skinbot's one sign convention (as ImplicitShape and ScalarGrid): negative inside. The
  // inside test is ray parity, so an inward-oriented copy of a closed mesh gives the same
  // signs; the design stage relies on this for bodies it has not re-oriented.
  const TriMesh out = icosphere(2);
  TriMesh in = out;
  in.F.col(1).swap(in.F.col(2));
  ASSERT_LT(mesh::checkMesh(in).signed_volume_m3, 0);
  const mesh::MeshDistance a(out), b(in);
  const MatX3 P = randomPoints(1000, -1.5, 1.5, 6);
  int inside = 0;
  for (int i = 0; i < P.rows(); ++i) {
    const Vec3 p = P.row(i).transpose();
    EXPECT_NEAR(a.signedDistance(p), b.signedDistance(p), 1e-12) << p.transpose();
    EXPECT_EQ(a.inside(p), b.inside(p)) << p.transpose();
    EXPECT_EQ(a.signedDistance(p) < 0, a.inside(p)) << p.transpose();
    inside += a.inside(p);
  }
  EXPECT_GT(inside, 50);
  EXPECT_LT(a.signedDistance(Vec3::Zero()), -0.9);  // the centre, about one radius deep
}

TEST(MeshDistance, PinchedVertexIsSplitAndFacesKeepTheirIndices) {
  // Two unit cubes sharing only the corner (1, 1, 1), as one vertex: a non-manifold vertex.
  const TriMesh a = unitCube();
  TriMesh m;
  m.V.resize(15, 3);
  // Vertex i >= 1 of the second cube is 7 + i; its corner 0 is (1, 1, 1), the first's vertex 7.
  m.V.topRows(8) = a.V;
  for (int i = 1; i < 8; ++i) m.V.row(7 + i) = a.V.row(i) + Eigen::RowVector3d(1, 1, 1);
  m.F.resize(24, 3);
  m.F.topRows(12) = a.F;
  for (int f = 0; f < 12; ++f)
    for (int k = 0; k < 3; ++k) m.F(12 + f, k) = a.F(f, k) == 0 ? 7 : 7 + a.F(f, k);
  ASSERT_EQ(mesh::checkMesh(m).nonmanifold_vertices, 1);
  const mesh::MeshDistance md(m);
  EXPECT_NEAR(md.signedDistance(Vec3(0.5, 0.5, 0.4)), -0.4, 1e-12);
  EXPECT_NEAR(md.signedDistance(Vec3(1.5, 1.6, 1.5)), -0.4, 1e-12);
  EXPECT_NEAR(md.signedDistance(Vec3(1.5, 0.5, 0.5)), 0.5, 1e-12);
  const MatX3 P = randomPoints(300, -0.5, 2.5, 8);
  for (int i = 0; i < P.rows(); ++i) {
    const Vec3 p = P.row(i).transpose();
    int f = -1;
    const Vec3 c = md.closestPoint(p, &f);
    ASSERT_GE(f, 0);
    ASSERT_LT(f, m.numFaces());
    // The reported face of `m` holds the closest point: on its plane, within its box.
    const Vec3 v0 = m.V.row(m.F(f, 0)), v1 = m.V.row(m.F(f, 1)), v2 = m.V.row(m.F(f, 2));
    EXPECT_NEAR((v1 - v0).cross(v2 - v0).normalized().dot(c - v0), 0, 1e-12);
    const Vec3 lo = v0.cwiseMin(v1).cwiseMin(v2), hi = v0.cwiseMax(v1).cwiseMax(v2);
    EXPECT_TRUE((c.array() >= lo.array() - 1e-12).all() && (c.array() <= hi.array() + 1e-12).all());
  }
}

TEST(MeshDistance, RejectsEmptyAndBadMeshes) {
  EXPECT_THROW(mesh::MeshDistance(TriMesh{}), Error);
  TriMesh bad = unitCube();
  bad.F(3, 1) = 42;
  EXPECT_THROW(mesh::MeshDistance{bad}, Error);
}

TEST(MeshDistance, Throughput) {
  const TriMesh s = icosphere(5);  // 20480 faces
  const auto t0 = std::chrono::steady_clock::now();
  const mesh::MeshDistance md(s);
  const auto t1 = std::chrono::steady_clock::now();
  // Points within 0.2 of the surface, as skin queries are (deep inside a sphere every
  // face is nearly equidistant, the AABB tree's worst case).
  MatX3 P = randomPoints(20000, -1, 1, 6);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> r(0.8, 1.2);
  for (int i = 0; i < P.rows(); ++i) P.row(i) *= r(rng) / P.row(i).norm();
  const VecX d1 = md.signedDistances(P, 1);
  const auto t2 = std::chrono::steady_clock::now();
  const VecX d2 = md.signedDistances(P, 2);
  const auto t3 = std::chrono::steady_clock::now();
  EXPECT_EQ(d1, d2);
  double sink = 0;
  for (int i = 0; i < P.rows(); ++i) sink += md.distance(P.row(i).transpose());
  const auto t4 = std::chrono::steady_clock::now();
  int in = 0;
  for (int i = 0; i < P.rows(); ++i) in += md.inside(P.row(i).transpose());
  const auto t5 = std::chrono::steady_clock::now();
  std::printf("unsigned %.0f/s, inside %.0f/s (%g %d)\n",
              P.rows() / std::chrono::duration<double>(t4 - t3).count(),
              P.rows() / std::chrono::duration<double>(t5 - t4).count(), sink, in);
  const double build = std::chrono::duration<double>(t1 - t0).count();
  const double q1 = P.rows() / std::chrono::duration<double>(t2 - t1).count();
  const double q2 = P.rows() / std::chrono::duration<double>(t3 - t2).count();
  std::printf("MeshDistance %d faces: build %.1f ms, %.0f signed queries/s (1 thread), %.0f (2)\n",
              s.numFaces(), 1e3 * build, q1, q2);
}

TEST(MeshDistance, CowThroughput) {
  const std::string path = SKINBOT_SOURCE_DIR "/robots/cow/cow.obj";  // robots/cow/ORIGIN.md
  TriMesh cow = io::readMesh(path);
  mesh::intakeMesh(cow, mesh::IntakeOptions{}, path);
  const auto t0 = std::chrono::steady_clock::now();
  const mesh::MeshDistance md(cow);
  const auto t1 = std::chrono::steady_clock::now();
  const Vec3 lo = cow.V.colwise().minCoeff(), hi = cow.V.colwise().maxCoeff();
  MatX3 P = randomPoints(20000, 0, 1, 9);
  for (int i = 0; i < P.rows(); ++i)
    P.row(i) = (lo + P.row(i).transpose().cwiseProduct(hi - lo)).transpose();
  const VecX d = md.signedDistances(P, 2);
  const auto t2 = std::chrono::steady_clock::now();
  int inside = 0;
  for (int i = 0; i < d.size(); ++i) inside += d[i] < 0;
  EXPECT_GT(inside, 0);
  // Every mesh vertex is on the surface.
  for (int v = 0; v < cow.numVertices(); v += 50)
    EXPECT_NEAR(md.distance(cow.V.row(v).transpose()), 0, 1e-12);
  std::printf(
      "cow MeshDistance %d faces: build %.1f ms, %.0f signed queries/s (2 threads, bbox points)\n",
      cow.numFaces(), 1e3 * std::chrono::duration<double>(t1 - t0).count(),
      P.rows() / std::chrono::duration<double>(t2 - t1).count());
}
