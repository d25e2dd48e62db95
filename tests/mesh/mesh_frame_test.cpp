#include "mesh/mesh_frame.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <filesystem>

#include "core/error.h"
#include "io/mesh_io.h"
#include "mesh/mesh_check.h"

using namespace skinbot;

namespace {
/// The third-party cow mesh, kept in the repository (robots/cow/ORIGIN.md).
std::string cowPath() { return SKINBOT_SOURCE_DIR "/robots/cow/cow.obj"; }

TriMesh frameTetrahedron() {
  TriMesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  m.F.resize(4, 3);
  m.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  return m;
}
}  // namespace

TEST(MeshFrame, RotationIsProperForEveryAxisPair) {
  const char* names[] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  int pairs = 0;
  for (const char* up : names)
    for (const char* fwd : names) {
      mesh::MeshPlacement p;
      p.up_axis = up, p.forward_axis = fwd;
      const Vec3 u = mesh::parseSignedAxis(up, "up"), f = mesh::parseSignedAxis(fwd, "fwd");
      if (u.dot(f) != 0) {
        EXPECT_THROW(mesh::placementRotation(p), Error) << up << " " << fwd;
        continue;
      }
      const Mat3 R = mesh::placementRotation(p);
      EXPECT_NEAR(R.determinant(), 1, 1e-15);
      EXPECT_TRUE((R * R.transpose()).isIdentity(1e-15));
      EXPECT_TRUE((R * f).isApprox(Vec3::UnitX()));
      EXPECT_TRUE((R * u).isApprox(Vec3::UnitZ()));
      ++pairs;
    }
  EXPECT_EQ(pairs, 24);  // the 24 proper axis permutations
}

TEST(MeshFrame, RejectsBadPlacements) {
  const TriMesh t = frameTetrahedron();
  mesh::MeshPlacement p;
  p.up_axis = "w";
  EXPECT_THROW(mesh::toWorldFrame(t, p), Error);
  p = {};
  p.forward_axis = "-z";  // parallel to up "+z"
  try {
    mesh::toWorldFrame(t, p);
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("must be orthogonal"), std::string::npos) << e.what();
  }
  p = {};
  p.scale = 0;
  EXPECT_THROW(mesh::toWorldFrame(t, p), Error);
  p = {};
  p.scale = 2, p.length_m = 1;
  EXPECT_THROW(mesh::toWorldFrame(t, p), Error);
  p = {};
  p.length_m = -1;
  EXPECT_THROW(mesh::toWorldFrame(t, p), Error);
}

TEST(MeshFrame, ScaleAndPlacement) {
  mesh::MeshPlacement p;
  p.scale = 0.5;
  p.up_axis = "-x";
  p.forward_axis = "+z";
  const TriMesh w = mesh::toWorldFrame(frameTetrahedron(), p);
  EXPECT_NEAR(w.V.col(2).minCoeff(), 0, 1e-15);
  EXPECT_NEAR(w.V.col(0).maxCoeff() + w.V.col(0).minCoeff(), 0, 1e-15);
  EXPECT_NEAR(w.V.col(1).maxCoeff() + w.V.col(1).minCoeff(), 0, 1e-15);
  // Up was -x: the mesh's x = 0 face (its top) is now the highest point, z = 0.5.
  EXPECT_NEAR(w.V(0, 2), 0.5, 1e-15);
  EXPECT_NEAR(mesh::checkMesh(w).signed_volume_m3, 0.125 / 6, 1e-15);
}

TEST(MeshFrame, CowToWorld) {
  const TriMesh cow = io::readMesh(cowPath());
  mesh::MeshPlacement p;
  p.up_axis = "+y";
  p.forward_axis = "+x";
  p.length_m = 0.45;
  const TriMesh w = mesh::toWorldFrame(cow, p);
  EXPECT_NEAR(w.V.col(0).maxCoeff() - w.V.col(0).minCoeff(), 0.45, 1e-12);
  EXPECT_NEAR(w.V.col(2).minCoeff(), 0, 1e-15);
  EXPECT_NEAR(w.V.col(0).maxCoeff() + w.V.col(0).minCoeff(), 0, 1e-12);
  EXPECT_NEAR(w.V.col(1).maxCoeff() + w.V.col(1).minCoeff(), 0, 1e-12);
  const double s = 0.45 / (cow.V.col(0).maxCoeff() - cow.V.col(0).minCoeff());
  const double v0 = mesh::checkMesh(cow).signed_volume_m3, v1 = mesh::checkMesh(w).signed_volume_m3;
  EXPECT_GT(v0, 0);
  EXPECT_NEAR(v1, v0 * s * s * s, 1e-9 * v1);  // right-handed: the volume keeps its sign
  // The cow's y (up) became z and its z became -y: heights are preserved.
  EXPECT_NEAR(w.V.col(2).maxCoeff(), s * (cow.V.col(1).maxCoeff() - cow.V.col(1).minCoeff()),
              1e-12);
}
