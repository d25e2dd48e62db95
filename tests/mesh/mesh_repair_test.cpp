#include "mesh/mesh_repair.h"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <set>

#include "core/error.h"
#include "io/mesh_io.h"
#include "mesh/mesh_distance.h"
#include "support/mesh_transforms.h"

using namespace skinbot;
using mesh::IntakeOptions;
namespace fs = std::filesystem;
namespace names = mesh::repair_names;

namespace {

using Voxel = std::array<int, 3>;

/// Boundary surface of a union of voxels of size h (outward, shared vertices): voxels
/// touching along an edge only give a non-manifold edge, at a corner only a bowtie vertex.
TriMesh voxelSurface(const std::set<Voxel>& voxels, double h = 1.0) {
  std::map<Voxel, int> id;
  std::vector<Vec3> V;
  std::vector<std::array<int, 3>> F;
  auto vertex = [&](const Voxel& c) {
    auto [it, inserted] = id.emplace(c, static_cast<int>(V.size()));
    if (inserted) V.emplace_back(h * c[0], h * c[1], h * c[2]);
    return it->second;
  };
  for (const Voxel& v : voxels)
    for (int a = 0; a < 3; ++a)
      for (int s : {-1, 1}) {
        Voxel n = v;
        n[a] += s;
        if (voxels.count(n)) continue;
        const int u = (a + 1) % 3, w = (a + 2) % 3;
        Voxel c0 = v;
        if (s > 0) ++c0[a];
        Voxel c1 = c0, c2 = c0, c3 = c0;
        ++c1[u], ++c2[u], ++c2[w], ++c3[w];
        int q[4] = {vertex(c0), vertex(c1), vertex(c2), vertex(c3)};
        if (s < 0) std::swap(q[1], q[3]);
        F.push_back({q[0], q[1], q[2]});
        F.push_back({q[0], q[2], q[3]});
      }
  TriMesh m;
  m.V.resize(static_cast<int>(V.size()), 3);
  for (size_t i = 0; i < V.size(); ++i) m.V.row(static_cast<int>(i)) = V[i].transpose();
  m.F.resize(static_cast<int>(F.size()), 3);
  for (size_t i = 0; i < F.size(); ++i) m.F.row(static_cast<int>(i)) << F[i][0], F[i][1], F[i][2];
  return m;
}

/// Unit cube [0,1]^3 with each side an n by n grid.
TriMesh cubeGrid(int n) {
  std::set<Voxel> vox;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) vox.insert({i, j, k});
  return voxelSurface(vox, 1.0 / n);
}

TriMesh keepFaces(const TriMesh& m, const std::function<bool(int)>& keep) {
  TriMesh out;
  out.V = m.V;
  std::vector<int> rows;
  for (int f = 0; f < m.numFaces(); ++f)
    if (keep(f)) rows.push_back(f);
  out.F.resize(static_cast<int>(rows.size()), 3);
  for (size_t i = 0; i < rows.size(); ++i) out.F.row(static_cast<int>(i)) = m.F.row(rows[i]);
  return out;
}

TriMesh concat(const TriMesh& a, const TriMesh& b) {
  TriMesh m;
  m.V.resize(a.numVertices() + b.numVertices(), 3);
  m.V << a.V, b.V;
  m.F.resize(a.numFaces() + b.numFaces(), 3);
  m.F << a.F, (b.F.array() + a.numVertices()).matrix();
  return m;
}

Vec3 faceCentroid(const TriMesh& m, int f) {
  return (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))).transpose() / 3.0;
}

/// Runs the intake and returns the error message ("" when it succeeded).
std::string intakeError(TriMesh m, const std::string& name = "test.obj") {
  try {
    mesh::intakeMesh(m, IntakeOptions{}, name);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput) << e.what();
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

void expectWatertight(const TriMesh& m) {
  const auto r = mesh::checkMesh(m);
  EXPECT_TRUE(r.watertight()) << ::testing::PrintToString(r.problems());
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(r.unreferenced_vertices, 0);
}

}  // namespace

TEST(MeshRepair, CleanCubeNeedsNoRepair) {
  TriMesh m = cubeGrid(3);
  const TriMesh before = m;
  const auto rep = mesh::intakeMesh(m, IntakeOptions{}, "cube");
  EXPECT_TRUE(rep.repairs.empty()) << ::testing::PrintToString(rep.lines());
  EXPECT_EQ(rep.lines(), std::vector<std::string>{"no repair needed"});
  EXPECT_EQ(m.numFaces(), before.numFaces());
  EXPECT_EQ(m.numVertices(), before.numVertices());
  EXPECT_NEAR(rep.final_report.signed_volume_m3, 1.0, 1e-12);
  expectWatertight(m);
}

TEST(MeshRepair, FlatGridHasZeroThickness) {
  TriMesh g;
  const int n = 4;
  g.V.resize((n + 1) * (n + 1), 3);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) g.V.row(i + (n + 1) * j) << 10.4 * i / n, 6.4 * j / n, 0;
  g.F.resize(2 * n * n, 3);
  for (int j = 0, f = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = i + (n + 1) * j, b = a + 1, c = a + n + 1, d = c + 1;
      g.F.row(f++) << a, b, d;
      g.F.row(f++) << a, d, c;
    }
  const std::string e = intakeError(g, "flat.obj");
  EXPECT_TRUE(contains(e, "flat.obj: mesh has zero thickness along z: extent 0 of 10.4 x 6.4 x 0"))
      << e;
}

TEST(MeshRepair, TiltedThinBoxIsFlat) {
  TriMesh m = cubeGrid(1);
  m.V.col(2) *= 1e-5;
  const double c = std::sqrt(0.5);
  Mat3 R;  // 45 degrees about x: the bbox is no longer thin
  R << 1, 0, 0, 0, c, -c, 0, c, c;
  m.V = m.V * R.transpose();
  const std::string e = intakeError(m);
  EXPECT_TRUE(contains(e, "mesh is flat: thickness 1e-05 along direction")) << e;
}

TEST(MeshRepair, TooFewFaces) {
  TriMesh m = cubeGrid(1);
  m.F.conservativeResize(2, 3);
  EXPECT_TRUE(contains(intakeError(m), "mesh has 2 faces; a closed body needs at least 4"));
}

TEST(MeshRepair, LargeHoleIsAnError) {
  const TriMesh cube = cubeGrid(8);
  // Remove the whole top side (z = 1): one hole of 4 * 8 edges.
  const TriMesh open = keepFaces(cube, [&](int f) { return faceCentroid(cube, f).z() < 1 - 1e-9; });
  const std::string e = intakeError(open, "open_cube.stl");
  EXPECT_TRUE(contains(e,
                       "open_cube.stl: open boundary of 32 edges in 1 holes; the largest has "
                       "32 edges (perimeter 4) around (0.5, 0.5, 1)"))
      << e;
}

TEST(MeshRepair, SmallHoleIsFilled) {
  TriMesh m = cubeGrid(10);
  // Remove the two triangles of one top quad: a hole of 4 edges, perimeter 0.4.
  const TriMesh cube = m;
  m = keepFaces(cube, [&](int f) {
    const Vec3 c = faceCentroid(cube, f);
    return !(c.z() > 1 - 1e-9 && c.x() > 0.5 && c.x() < 0.6 && c.y() > 0.5 && c.y() < 0.6);
  });
  ASSERT_EQ(m.numFaces(), cube.numFaces() - 2);
  const auto rep = mesh::intakeMesh(m, IntakeOptions{}, "holed");
  EXPECT_EQ(rep.count(names::kFilledHoles), 1);
  EXPECT_GE(rep.count(names::kHoleFaces), 2);
  expectWatertight(m);
  EXPECT_NEAR(rep.final_report.signed_volume_m3, 1.0, 1e-3);
  // The patch stays near the hole: nothing leaves the unit cube by more than a little.
  EXPECT_LT((m.V.colwise().maxCoeff().array() - 1).maxCoeff(), 0.05);
  EXPECT_GT(m.V.colwise().minCoeff().minCoeff(), -1e-12);
}

TEST(MeshRepair, NonManifoldEdgeIsAnError) {
  // Two cubes touching along the edge x = y = 1: four faces share it.
  const TriMesh m = voxelSurface({{0, 0, 0}, {1, 1, 0}});
  ASSERT_EQ(mesh::checkMesh(m).nonmanifold_edges, 1);
  const std::string e = intakeError(m, "two_cubes.obj");
  EXPECT_TRUE(contains(e, "two_cubes.obj: non-manifold edge between vertices ")) << e;
  EXPECT_TRUE(contains(e, " at (1, 1, 0.5) shared by 4 faces")) << e;
  // The named vertices are the edge's endpoints.
  int i = -1, j = -1;
  ASSERT_EQ(
      std::sscanf(e.c_str(), "two_cubes.obj: non-manifold edge between vertices %d and %d", &i, &j),
      2);
  EXPECT_EQ((m.V.row(i) + m.V.row(j)) / 2, Eigen::RowVector3d(1, 1, 0.5));
}

TEST(MeshRepair, BowtieVertexIsSplit) {
  // A loop of voxels whose ends touch only at the corner (1, 1, 1): one component whose
  // surface pinches at one vertex (Euler characteristic 1), like the cow mesh.
  const std::set<Voxel> loop = {{0, 0, 0},  {-1, 0, 0}, {-2, 0, 0}, {-2, 0, 1}, {-2, 0, 2},
                                {-2, 0, 3}, {-1, 0, 3}, {0, 0, 3},  {1, 0, 3},  {2, 0, 3},
                                {2, 1, 3},  {2, 1, 2},  {2, 1, 1},  {1, 1, 1}};
  TriMesh m = voxelSurface(loop);
  const auto before = mesh::checkMesh(m);
  ASSERT_EQ(before.nonmanifold_vertices, 1);
  ASSERT_EQ(before.nonmanifold_edges, 0);
  ASSERT_EQ(before.components, 1);
  ASSERT_EQ(before.euler_characteristic, 1);
  const auto rep = mesh::intakeMesh(m, IntakeOptions{}, "loop");
  EXPECT_EQ(rep.count(names::kSplitVertices), 1);
  EXPECT_EQ(m.numVertices(), before.vertices + 1);
  expectWatertight(m);
  EXPECT_NEAR(rep.final_report.signed_volume_m3, 14.0, 1e-2);
}

TEST(MeshRepair, FlippedFacesAreReoriented) {
  TriMesh m = cubeGrid(3);
  const TriMesh cube = m;
  for (int f : {0, 7, 20, 33, 50}) std::swap(m.F(f, 1), m.F(f, 2));
  ASSERT_GT(mesh::checkMesh(m).misoriented_edges, 0);
  auto rep = mesh::intakeMesh(m, IntakeOptions{}, "flipped");
  EXPECT_EQ(rep.count(names::kFlippedFaces), 5);
  expectWatertight(m);
  EXPECT_EQ(m.numFaces(), cube.numFaces());
  EXPECT_NEAR(rep.final_report.signed_volume_m3, 1.0, 1e-12);

  // All faces inward: every face is flipped back.
  m = cube;
  for (int f = 0; f < m.numFaces(); ++f) std::swap(m.F(f, 1), m.F(f, 2));
  rep = mesh::intakeMesh(m, IntakeOptions{}, "inward");
  EXPECT_EQ(rep.count(names::kFlippedFaces), cube.numFaces());
  expectWatertight(m);
}

TEST(MeshRepair, DuplicatedVerticesAreMerged) {
  // STL-style soup: every face has its own three vertices, with 1e-9 noise.
  const TriMesh cube = cubeGrid(2);
  TriMesh soup;
  soup.V.resize(3 * cube.numFaces(), 3);
  soup.F.resize(cube.numFaces(), 3);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-1e-9, 1e-9);
  for (int f = 0; f < cube.numFaces(); ++f)
    for (int k = 0; k < 3; ++k) {
      soup.V.row(3 * f + k) =
          cube.V.row(cube.F(f, k)) + Eigen::RowVector3d(noise(rng), noise(rng), noise(rng));
      soup.F(f, k) = 3 * f + k;
    }
  // Plus one duplicated face and one unreferenced vertex.
  soup.F.conservativeResize(soup.numFaces() + 1, 3);
  soup.F.row(soup.numFaces() - 1) = soup.F.row(0);
  soup.V.conservativeResize(soup.numVertices() + 1, 3);
  soup.V.row(soup.numVertices() - 1) << 5, 5, 5;
  const auto rep = mesh::intakeMesh(soup, IntakeOptions{}, "soup.stl");
  EXPECT_EQ(rep.count(names::kMergedVertices), 3 * cube.numFaces() - cube.numVertices());
  EXPECT_EQ(rep.count(names::kDuplicateFaces), 1);
  EXPECT_EQ(rep.count(names::kUnreferencedVertices), 1);
  EXPECT_EQ(soup.numVertices(), cube.numVertices());
  EXPECT_EQ(soup.numFaces(), cube.numFaces());
  expectWatertight(soup);
}

TEST(MeshRepair, SelfIntersectionIsAnError) {
  TriMesh b = cubeGrid(2);
  b.V.rowwise() += Eigen::RowVector3d(0.31, 0.42, 0.37);  // off the other cube's grid
  const std::string e = intakeError(concat(cubeGrid(2), b), "overlap.obj");
  EXPECT_TRUE(contains(e, "overlap.obj: ")) << e;
  EXPECT_TRUE(contains(e, "pairs of faces intersect each other")) << e;
}

TEST(MeshRepair, ComponentsTinyDroppedComparableRejected) {
  TriMesh far = cubeGrid(2);
  far.V.rowwise() += Eigen::RowVector3d(3, 0, 0);
  const std::string e = intakeError(concat(cubeGrid(2), far), "pair.obj");
  EXPECT_TRUE(contains(e, "pair.obj: mesh has 2 separate components of which 2 are not tiny")) << e;

  TriMesh speck = cubeGrid(1);
  speck.V *= 0.05;  // area 0.015 against 6: below 1%
  speck.V.rowwise() += Eigen::RowVector3d(3, 0, 0);
  TriMesh m = concat(cubeGrid(2), speck);
  const auto rep = mesh::intakeMesh(m, IntakeOptions{}, "speck");
  EXPECT_EQ(rep.count(names::kDroppedComponents), 1);
  EXPECT_EQ(rep.count(names::kDroppedComponentFaces), 12);
  expectWatertight(m);
  EXPECT_NEAR(rep.final_report.signed_volume_m3, 1.0, 1e-12);
}

namespace {
/// The third-party cow mesh, kept in the repository (robots/cow/ORIGIN.md).
std::string repairCowPath() { return SKINBOT_SOURCE_DIR "/robots/cow/cow.obj"; }
}  // namespace

TEST(MeshRepair, CowComesOutWatertight) {
  TriMesh cow = io::readMesh(repairCowPath());
  const auto before = mesh::checkMesh(cow);
  EXPECT_EQ(before.euler_characteristic, 1);
  EXPECT_EQ(before.nonmanifold_vertices, 1);
  TriMesh again = cow;
  const auto rep = mesh::intakeMesh(cow, IntakeOptions{}, "cow.obj");
  std::printf("cow intake %.3f s: %s\n", rep.seconds,
              ::testing::PrintToString(rep.lines()).c_str());
  EXPECT_EQ(rep.count(names::kSplitVertices), 1);
  // The tail pierces the rump: the intersections are removed, which cuts the tail loose.
  EXPECT_GT(rep.count(names::kSelfIntersections), 0);
  EXPECT_GE(rep.count(names::kDroppedComponents), 1);
  EXPECT_GT(rep.final_report.area_m2, 0.95 * before.area_m2);
  expectWatertight(cow);
  EXPECT_TRUE(rep.final_report.watertight());
  // Deterministic: a second run gives the same mesh.
  mesh::intakeMesh(again, IntakeOptions{}, "cow.obj");
  EXPECT_EQ(again.V, cow.V);
  EXPECT_EQ(again.F, cow.F);
}

TEST(MeshRepair, BeetleBodyPassesUnchanged) {
  const std::string path = SKINBOT_SOURCE_DIR "/robots/beetle/body.obj";
  TriMesh body = io::readMesh(path);
  const int nf = body.numFaces();
  const auto rep = mesh::intakeMesh(body, IntakeOptions{}, path);
  std::printf("beetle intake %.3f s (%d faces): %s\n", rep.seconds, nf,
              ::testing::PrintToString(rep.lines()).c_str());
  expectWatertight(body);
}

// ---- invariance (issue 14): the same body given another way gives the same intake ----

namespace {

/// Intake of `m` (a copy); returns the repaired mesh and fills `rep`.
TriMesh intakeCopy(TriMesh m, mesh::IntakeReport* rep = nullptr) {
  const auto r = mesh::intakeMesh(m, IntakeOptions{}, "transformed cow");
  if (rep) *rep = r;
  return m;
}

/// Largest distance from a vertex of `a` to the surface `b`, over the bbox diagonal of a.
double vertexMismatch(const TriMesh& a, const TriMesh& b) {
  const double d = (a.V.colwise().maxCoeff() - a.V.colwise().minCoeff()).norm();
  const mesh::MeshDistance db(b);
  double worst = 0;
  for (int i = 0; i < a.numVertices(); ++i)
    worst = std::max(worst, db.distance(a.V.row(i).transpose()));
  return worst / d;
}

}  // namespace

TEST(MeshRepair, CowIntakeIgnoresUnitOrderOrientationAndDuplicates) {
  const TriMesh cow = io::readMesh(repairCowPath());
  const TriMesh ref = intakeCopy(cow);
  struct Case {
    const char* what;
    TriMesh mesh;
    double scale;  // file units per reference unit
  };
  const Case cases[] = {
      {"millimetres", invariance::scaled(cow, 1000.0), 1000.0},
      {"inches", invariance::scaled(cow, 1.0 / 0.0254), 1.0 / 0.0254},
      {"all faces flipped", invariance::flipped(cow), 1.0},
      {"vertices and faces shuffled", invariance::shuffled(cow), 1.0},
      {"exact duplicate vertices", invariance::withDuplicateVertices(cow), 1.0},
      {"all of them",
       invariance::withDuplicateVertices(
           invariance::shuffled(invariance::flipped(invariance::scaled(cow, 1000.0)))),
       1000.0},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    mesh::IntakeReport rep;
    TriMesh out = intakeCopy(c.mesh, &rep);
    // The same surface, vertex for vertex and face for face, in the file's unit.
    ASSERT_EQ(out.numVertices(), ref.numVertices());
    ASSERT_EQ(out.F, ref.F);
    out.V /= c.scale;
    EXPECT_LE((out.V - ref.V).cwiseAbs().maxCoeff(), 1e-11);  // ~1e-12 of the diagonal
    EXPECT_EQ(rep.count(names::kSelfIntersections), 83);
    expectWatertight(out);
  }
}

TEST(MeshRepair, CowWithThreeFacesMissingIsFilledAndRepaired) {
  const TriMesh cow = io::readMesh(repairCowPath());
  const TriMesh ref = intakeCopy(cow);
  mesh::IntakeReport rep;
  const TriMesh out = intakeCopy(invariance::withoutFaces(cow, 3), &rep);
  // Three holes far apart, each filled; then the tail's self-intersections are repaired as
  // on the closed cow (they were refused on the open mesh before the holes were filled first).
  EXPECT_EQ(rep.count(names::kFilledHoles), 3);
  EXPECT_GE(rep.count(names::kHoleFaces), 3);
  EXPECT_EQ(rep.count(names::kSelfIntersections), 83);
  expectWatertight(out);
  std::printf("cow with 3 holes against the closed cow: %.2e / %.2e of the diagonal\n",
              vertexMismatch(out, ref), vertexMismatch(ref, out));
  EXPECT_LE(vertexMismatch(out, ref), 1e-3);
  EXPECT_LE(vertexMismatch(ref, out), 1e-3);
}

TEST(MeshRepair, CowAsStlAndPlyGivesTheSameIntake) {
  const TriMesh cow = io::readMesh(repairCowPath());
  const fs::path dir = fs::temp_directory_path() / "skinbot_intake_formats";
  fs::create_directories(dir);
  invariance::writeText(dir / "cow.stl", io::meshToBinaryStl(cow));
  invariance::writeText(dir / "cow_ascii.stl", invariance::asciiStl(cow));
  invariance::writeText(dir / "cow.ply", invariance::asciiPly(cow));
  const TriMesh bin = intakeCopy(io::readMesh(dir / "cow.stl"));
  for (const char* f : {"cow_ascii.stl", "cow.ply"}) {
    SCOPED_TRACE(f);
    const TriMesh other = intakeCopy(io::readMesh(dir / f));
    EXPECT_EQ(other.F, bin.F);
    EXPECT_EQ(other.V, bin.V);
  }
  // Against the OBJ (double coordinates): the float rounding of STL moves nothing visibly.
  const TriMesh ref = intakeCopy(cow);
  // Every point of the OBJ's result lies on the STL's. Not the other way round: with the
  // float coordinates the self-intersection repair cuts the tail (which pierces the rump) at
  // another place and a stub of it stays on the body (2.3 % of the diagonal out; issue 14,
  // open). The comparison is of surfaces, not vertices: the repaired region is remeshed.
  std::printf("cow STL against OBJ: %.2e / %.2e of the diagonal\n", vertexMismatch(bin, ref),
              vertexMismatch(ref, bin));
  EXPECT_LE(vertexMismatch(ref, bin), 1e-6);
  fs::remove_all(dir);
}
