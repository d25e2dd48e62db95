// Signed volumes (mesh/signed_volume.h): orientation sign, translation invariance of a closed
// mesh's volume, and agreement with an independent decomposition into tetrahedra.
#include "mesh/signed_volume.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "mesh/mesh_check.h"
#include "mesh/mesh_primitives.h"

using namespace skinbot;

TEST(SignedVolume, TetrahedronSignFollowsOrientation) {
  const Vec3 a(0.1, 0.2, 0.3), b(0.4, 0.2, 0.3), c(0.1, 0.6, 0.3), d(0.1, 0.2, 0.8);
  // Right-angled corner at a: legs 0.3, 0.4, 0.5.
  EXPECT_NEAR(mesh::tetSignedVolume(a, b, c, d), 0.3 * 0.4 * 0.5 / 6, 1e-15);
  EXPECT_NEAR(mesh::tetSignedVolume(a, c, b, d), -0.3 * 0.4 * 0.5 / 6, 1e-15);
  EXPECT_NEAR(mesh::tetSignedVolume(b, c, d, a), -mesh::tetSignedVolume(a, b, c, d), 1e-15);
  EXPECT_EQ(mesh::tetSignedVolume(a, b, c, 0.5 * (a + b)), 0.0);  // flat
}

TEST(SignedVolume, ClosedMeshVolumeIsTranslationInvariantAndSigned) {
  mesh::Frame f;
  f.R_WF = Eigen::AngleAxisd(0.6, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  const TriMesh box = mesh::makeBox(Vec3(0.02, 0.03, 0.05), f);
  EXPECT_NEAR(mesh::signedVolume(box), 0.02 * 0.03 * 0.05, 1e-17);
  TriMesh moved = box;
  moved.V.rowwise() += Vec3(1.5, -0.7, 2.0).transpose();
  EXPECT_NEAR(mesh::signedVolume(moved), 0.02 * 0.03 * 0.05, 1e-15);
  TriMesh inward = box;
  inward.F.col(1).swap(inward.F.col(2));
  EXPECT_NEAR(mesh::signedVolume(inward), -0.02 * 0.03 * 0.05, 1e-17);
  EXPECT_EQ(mesh::signedVolume(TriMesh{}), 0.0);
  // checkMesh reports the same routine's value.
  EXPECT_EQ(mesh::checkMesh(moved).signed_volume_m3, mesh::signedVolume(moved));
}

TEST(SignedVolume, SphereEqualsSumOfTetsFromItsCentre) {
  // An independent decomposition: tets from the centre instead of the origin.
  const Vec3 centre(0.3, -0.1, 0.2);
  mesh::Frame f;
  f.p_WF = centre;
  const TriMesh s = mesh::makeSphere(0.05, 32, 16, f);
  double v = 0;
  for (int t = 0; t < s.numFaces(); ++t)
    v += mesh::tetSignedVolume(centre, s.V.row(s.F(t, 0)), s.V.row(s.F(t, 1)), s.V.row(s.F(t, 2)));
  EXPECT_NEAR(mesh::signedVolume(s), v, 1e-15);
  const double ball = 4.0 / 3.0 * std::numbers::pi * std::pow(0.05, 3);
  EXPECT_LT(v, ball);  // an inscribed polyhedron
  EXPECT_GT(v, 0.97 * ball);
}
