// Mesh booleans (mesh/mesh_boolean.h), primitives (mesh/mesh_primitives.h) and the winding
// number (mesh/winding_number.h): analytic volumes and closedness of the results.
#include "mesh/mesh_boolean.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "core/error.h"
#include "mesh/mesh_check.h"
#include "mesh/mesh_primitives.h"
#include "mesh/winding_number.h"

using namespace skinbot;

namespace {

double polygonArea(double r, int n) { return 0.5 * n * r * r * std::sin(2 * std::numbers::pi / n); }

void expectWatertight(const TriMesh& m, const char* what) {
  const mesh::MeshReport rep = mesh::checkMesh(m);
  EXPECT_TRUE(rep.watertight()) << what << ": " << ::testing::PrintToString(rep.problems());
}

mesh::Frame rotated(const Vec3& p, double angle, const Vec3& axis) {
  mesh::Frame f;
  f.R_WF = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  f.p_WF = p;
  return f;
}

}  // namespace

TEST(MeshPrimitives, ClosedWithExactPolyhedralVolumes) {
  const mesh::Frame f = rotated(Vec3(0.1, -0.2, 0.3), 0.7, Vec3(1, 2, 3));
  const TriMesh box = mesh::makeBox(Vec3(0.01, 0.02, 0.03), f);
  expectWatertight(box, "box");
  EXPECT_NEAR(mesh::checkMesh(box).signed_volume_m3, 0.01 * 0.02 * 0.03, 1e-15);
  const TriMesh cyl = mesh::makeCylinder(0.01, 0.05, 24, f);
  expectWatertight(cyl, "cylinder");
  EXPECT_NEAR(mesh::checkMesh(cyl).signed_volume_m3, polygonArea(0.01, 24) * 0.05, 1e-15);
  const TriMesh sph = mesh::makeSphere(0.02, 32, 16, f);
  expectWatertight(sph, "sphere");
  const double vs = 4.0 / 3.0 * std::numbers::pi * std::pow(0.02, 3);
  EXPECT_LT(mesh::checkMesh(sph).signed_volume_m3, vs);  // inscribed polyhedron
  EXPECT_GT(mesh::checkMesh(sph).signed_volume_m3, 0.95 * vs);
  const TriMesh cap = mesh::makeCapsule(0.01, 0.03, 32, 8, f);
  expectWatertight(cap, "capsule");
  const double vc = std::numbers::pi * 1e-4 * 0.03 + 4.0 / 3.0 * std::numbers::pi * 1e-6;
  EXPECT_NEAR(mesh::checkMesh(cap).signed_volume_m3 / vc, 1.0, 0.03);
  // Every vertex of the sphere lies on it.
  for (int v = 0; v < sph.numVertices(); ++v)
    EXPECT_NEAR((sph.V.row(v).transpose() - f.p_WF).norm(), 0.02, 1e-15);
}

TEST(MeshBoolean, BoxMinusCylinderHasTheAnalyticVolume) {
  const double a = 0.04, r = 0.01;
  const TriMesh box = mesh::makeBox(Vec3(a, a, a));
  for (int n : {16, 64}) {
    // A through hole along z, tilted off the axes so no face is axis-aligned with the box.
    const TriMesh cyl = mesh::makeCylinder(r, 3 * a, n);
    const TriMesh d = mesh::meshDifference(box, cyl);
    expectWatertight(d, "box minus cylinder");
    const double v = mesh::checkMesh(d).signed_volume_m3;
    // Exactly the polygon prism removed; within discretisation of the circle.
    EXPECT_NEAR(v, a * a * a - polygonArea(r, n) * a, 1e-12 * a * a * a) << n;
    const double analytic = a * a * a - std::numbers::pi * r * r * a;
    const double disc = (std::numbers::pi * r * r - polygonArea(r, n)) * a;
    EXPECT_NEAR(v, analytic, 1.01 * disc) << n;
    EXPECT_EQ(mesh::checkMesh(d).euler_characteristic, 0) << "a box with one hole is a torus";
  }
}

TEST(MeshBoolean, UnionAndIntersectionOfOverlappingBoxes) {
  const TriMesh a = mesh::makeBox(Vec3(0.02, 0.02, 0.02));
  mesh::Frame f;
  f.p_WF = Vec3(0.01, 0.005, 0.0);  // overlap 0.01 x 0.015 x 0.02, coplanar faces at z = ±0.01
  const TriMesh b = mesh::makeBox(Vec3(0.02, 0.02, 0.02), f);
  const double overlap = 0.01 * 0.015 * 0.02;
  const TriMesh u = mesh::meshUnion(a, b);
  const TriMesh i = mesh::meshIntersection(a, b);
  expectWatertight(u, "union");
  expectWatertight(i, "intersection");
  EXPECT_NEAR(mesh::checkMesh(u).signed_volume_m3, 2 * 8e-6 - overlap, 1e-15);
  EXPECT_NEAR(mesh::checkMesh(i).signed_volume_m3, overlap, 1e-15);
  // Disjoint intersection is empty.
  mesh::Frame far;
  far.p_WF = Vec3(1, 0, 0);
  EXPECT_EQ(mesh::meshIntersection(a, mesh::makeBox(Vec3(0.02, 0.02, 0.02), far)).numFaces(), 0);
}

TEST(MeshBoolean, ChainStaysExactAndClipHalvesASymmetricSolid) {
  // A rotated box with a blind pocket and four holes, in one exact chain.
  const mesh::Frame f = rotated(Vec3(0.3, 0.1, -0.2), 0.4, Vec3(0, 1, 1));
  std::vector<mesh::BooleanStep> steps;
  mesh::Frame pocket = f;
  pocket.p_WF = f.apply(Vec3(0, 0, 0.01));
  steps.push_back(
      {mesh::BooleanOp::kDifference, mesh::makeBox(Vec3(0.02, 0.01, 0.02), pocket), "pocket"});
  for (int k = 0; k < 4; ++k) {
    mesh::Frame h = f;
    h.p_WF = f.apply(Vec3(k % 2 ? 0.015 : -0.015, k / 2 ? 0.008 : -0.008, 0.01));
    steps.push_back(
        {mesh::BooleanOp::kDifference, mesh::makeCylinder(0.001, 0.012, 12, h), "hole"});
  }
  const TriMesh m = mesh::applyBooleans(mesh::makeBox(Vec3(0.04, 0.025, 0.02), f), steps);
  expectWatertight(m, "chain");
  const double expect =
      0.04 * 0.025 * 0.02 - 0.02 * 0.01 * 0.01 - 4 * polygonArea(0.001, 12) * 0.006;
  EXPECT_NEAR(mesh::checkMesh(m).signed_volume_m3, expect, 1e-14);

  const TriMesh s = mesh::makeSphere(0.02, 24, 12);  // symmetric about z = 0
  const TriMesh lower = mesh::clipToHalfSpace(s, Vec3::Zero(), Vec3::UnitZ());
  expectWatertight(lower, "clipped sphere");
  EXPECT_NEAR(mesh::checkMesh(lower).signed_volume_m3, 0.5 * mesh::checkMesh(s).signed_volume_m3,
              1e-15);
  EXPECT_LE(lower.V.col(2).maxCoeff(), 1e-15);
}

TEST(MeshBoolean, CoplanarBoxesGiveExactVolumes) {
  // Boxes [0, 2]^3 and [1, 3]^3 (m) share face planes: the exact kernel keeps every volume
  // exact; a chain whose last tool only touches the first result along faces stays closed.
  mesh::Frame fa, fb, fc;
  fa.p_WF = Vec3(1, 1, 1), fb.p_WF = Vec3(2, 2, 2), fc.p_WF = Vec3(2.75, 2.75, 2.75);
  const TriMesh a = mesh::makeBox(Vec3(2, 2, 2), fa), b = mesh::makeBox(Vec3(2, 2, 2), fb);
  EXPECT_NEAR(mesh::checkMesh(mesh::meshUnion(a, b)).signed_volume_m3, 15.0, 1e-12);
  EXPECT_NEAR(mesh::checkMesh(mesh::meshDifference(a, b)).signed_volume_m3, 7.0, 1e-12);
  EXPECT_NEAR(mesh::checkMesh(mesh::meshIntersection(a, b)).signed_volume_m3, 1.0, 1e-12);
  // (a \ b) meets [1.5, 4]^3 only in [1.5, 2]^3 \ b, which is empty: the volumes add.
  const TriMesh c = mesh::applyBooleans(
      a, {{mesh::BooleanOp::kDifference, b, "b"},
          {mesh::BooleanOp::kUnion, mesh::makeBox(Vec3(2.5, 2.5, 2.5), fc), "c"}});
  expectWatertight(c, "chain of coplanar boxes");
  EXPECT_NEAR(mesh::checkMesh(c).signed_volume_m3, 7.0 + 2.5 * 2.5 * 2.5, 1e-12);
}

TEST(MeshBoolean, MoldLikeHalvesPartitionTheCavity) {
  // What the skin molds do: a block minus a tilted solid and a channel, cut at a plane into
  // two halves, keys added to one half and subtracted from the other. Rounded once per
  // chain, every part stays watertight, and the keys move volume from B to A only. Solid and
  // channel are point-symmetric about c on the plane, so the plane halves the cavity.
  const Vec3 c(0.001, -0.002, 0.0);
  const mesh::Frame tilt = rotated(c, 0.5, Vec3(1, 1, 0));
  const TriMesh block = mesh::makeBox(Vec3(0.08, 0.06, 0.05));
  const TriMesh solid = mesh::makeSphere(0.018, 24, 12, tilt);
  const mesh::Frame up = mesh::frameWithZAxis(c, Vec3(0.1, 0, 1));
  const TriMesh channel = mesh::makeCylinder(0.002, 0.1, 12, up);
  const TriMesh cavity = mesh::applyBooleans(block,
                                             {{mesh::BooleanOp::kDifference, solid, "solid"},
                                              {mesh::BooleanOp::kDifference, channel, "channel"}},
                                             "block");
  expectWatertight(cavity, "cavity");
  const TriMesh keys = mesh::concatenateMeshes(
      mesh::makeSphere(0.004, 12, 6, rotated(Vec3(-0.03, -0.02, 0.0), 0.2, Vec3::UnitZ())),
      mesh::makeSphere(0.004, 12, 6, rotated(Vec3(0.03, 0.02, 0.0), 0.3, Vec3::UnitZ())));
  mesh::Frame below, above;
  below.p_WF = Vec3(0, 0, -0.05), above.p_WF = Vec3(0, 0, 0.05);
  const TriMesh half = mesh::makeBox(Vec3(0.1, 0.1, 0.1), below);
  const TriMesh other = mesh::makeBox(Vec3(0.1, 0.1, 0.1), above);
  const TriMesh a = mesh::applyBooleans(cavity, {{mesh::BooleanOp::kIntersection, half, "A"},
                                                 {mesh::BooleanOp::kUnion, keys, "keys"}});
  const TriMesh b = mesh::applyBooleans(cavity, {{mesh::BooleanOp::kIntersection, other, "B"},
                                                 {mesh::BooleanOp::kDifference, keys, "keys"}});
  expectWatertight(a, "half A");
  expectWatertight(b, "half B");
  const double va = mesh::checkMesh(a).signed_volume_m3, vb = mesh::checkMesh(b).signed_volume_m3;
  const double v_cavity = mesh::checkMesh(cavity).signed_volume_m3;
  EXPECT_NEAR(va + vb, v_cavity, 1e-12);
  // Each key's upper half (half its volume) moved from B to A.
  EXPECT_NEAR(va - vb, mesh::checkMesh(keys).signed_volume_m3, 1e-11);
}

TEST(MeshBoolean, RejectsOpenOrInwardOperands) {
  TriMesh open = mesh::makeBox(Vec3(0.01, 0.01, 0.01));
  open.F.conservativeResize(open.F.rows() - 1, 3);
  try {
    mesh::meshUnion(open, mesh::makeBox(Vec3(0.01, 0.01, 0.01)));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    EXPECT_NE(std::string(e.what()).find("closed"), std::string::npos) << e.what();
  }
  TriMesh inward = mesh::makeBox(Vec3(0.01, 0.01, 0.01));
  inward.F.col(1).swap(inward.F.col(2));
  EXPECT_THROW(mesh::meshDifference(mesh::makeBox(Vec3(0.02, 0.02, 0.02)), inward), Error);
  // An operand that intersects itself is refused unless the caller turns the check off.
  const TriMesh two = mesh::concatenateMeshes(
      mesh::makeBox(Vec3(0.02, 0.02, 0.02)),
      mesh::makeBox(Vec3(0.02, 0.02, 0.02), rotated(Vec3(0.005, 0, 0), 0.3, Vec3::UnitZ())));
  mesh::Frame away;
  away.p_WF = Vec3(0.1, 0, 0);
  const TriMesh far_box = mesh::makeBox(Vec3(0.01, 0.01, 0.01), away);
  try {
    mesh::meshUnion(two, far_box);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("intersects itself"), std::string::npos) << e.what();
  }
  mesh::BooleanOptions unchecked;
  unchecked.check_self_intersections = false;
  const TriMesh u =
      mesh::applyBooleans(mesh::makeBox(Vec3(0.02, 0.02, 0.02)),
                          {{mesh::BooleanOp::kUnion, far_box, "far box"}}, "box", unchecked);
  EXPECT_NEAR(mesh::checkMesh(u).signed_volume_m3, 8e-6 + 1e-6, 1e-18);
  EXPECT_FALSE(mesh::selfIntersects(mesh::makeSphere(0.01, 12, 6)));
  EXPECT_TRUE(mesh::selfIntersects(mesh::concatenateMeshes(
      mesh::makeBox(Vec3(0.02, 0.02, 0.02)),
      mesh::makeBox(Vec3(0.02, 0.02, 0.02), rotated(Vec3(0.005, 0, 0), 0.3, Vec3::UnitZ())))));
}

TEST(MeshBoolean, SelfIntersectingFacesAreTheCrossingOnesOnly) {
  // Box a, box b overlapping it (5 mm along x, turned 0.3 rad) and a box 100 mm away, as one mesh:
  // only faces of the overlapping pair are reported, each once, and none of the far box.
  const TriMesh a = mesh::makeBox(Vec3(0.02, 0.02, 0.02));
  const TriMesh b = mesh::makeBox(Vec3(0.02, 0.02, 0.02), rotated(Vec3(0.005, 0, 0), 0.3, Vec3::UnitZ()));
  const TriMesh far = mesh::makeBox(Vec3(0.02, 0.02, 0.02), rotated(Vec3(0.1, 0, 0), 0.0, Vec3::UnitZ()));
  const TriMesh m = mesh::concatenateMeshes(mesh::concatenateMeshes(a, b), far);
  const std::vector<int> f = mesh::selfIntersectingFaces(m);
  ASSERT_FALSE(f.empty());
  EXPECT_TRUE(std::is_sorted(f.begin(), f.end()));
  EXPECT_EQ(std::adjacent_find(f.begin(), f.end()), f.end());
  const int ab = a.numFaces() + b.numFaces();
  for (const int i : f) EXPECT_LT(i, ab) << "a face of the far box";
  bool in_a = false, in_b = false;
  for (const int i : f) (i < a.numFaces() ? in_a : in_b) = true;
  EXPECT_TRUE(in_a && in_b);
  EXPECT_TRUE(mesh::selfIntersectingFaces(mesh::makeSphere(0.01, 12, 6)).empty());
}

TEST(WindingNumber, OneInsideZeroOutsideTwoInNestedShells) {
  const TriMesh s = mesh::makeSphere(0.02, 16, 8);
  EXPECT_NEAR(mesh::windingNumber(s, Vec3(0.001, 0.002, -0.003)), 1.0, 1e-9);
  EXPECT_NEAR(mesh::windingNumber(s, Vec3(0.03, 0.0, 0.0)), 0.0, 1e-9);
  const TriMesh two = mesh::concatenateMeshes(s, mesh::makeBox(Vec3(0.01, 0.01, 0.01)));
  EXPECT_NEAR(mesh::windingNumber(two, Vec3::Zero()), 2.0, 1e-9);
  EXPECT_TRUE(mesh::insideMesh(s, Vec3::Zero()));
  EXPECT_FALSE(mesh::insideMesh(s, Vec3(0, 0, 0.05)));
}
