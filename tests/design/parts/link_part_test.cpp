// Printed link parts (design/parts/link_part.h) of the beetle: closed, around their segments,
// bays that hold the servo, pilot holes that do not scale with the link.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "core/error.h"
#include "design/parts/beetle_parts.h"
#include "design/parts/link_part.h"
#include "design/robot_spec.h"
#include "mesh/mesh_check.h"
#include "mesh/winding_number.h"

using namespace skinbot;

namespace {

using skinbot::test::beetleParts;
using skinbot::test::beetleSpec;

/// Lengthens link `li` by `extra` m and moves its descendants so the chain stays connected.
design::RobotSpec lengthened(design::RobotSpec r, int li, double extra) {
  const Vec3 shift = extra * r.links[static_cast<size_t>(li)].direction_W;
  r.links[static_cast<size_t>(li)].length_m += extra;
  for (size_t k = static_cast<size_t>(li) + 1; k < r.links.size(); ++k) {
    int a = r.links[k].parent;
    while (a > li) a = r.links[static_cast<size_t>(a)].parent;
    if (a == li) r.links[k].p_WJ += shift;
  }
  return r;
}

}  // namespace

TEST(PartsLink, BeetlePartsAreWatertightAndHoldTheirSegments) {
  const auto& parts = beetleParts();
  const auto& robot = beetleSpec();
  ASSERT_EQ(parts.size(), robot.links.size());
  for (size_t i = 0; i < parts.size(); ++i) {
    const design::LinkPart& p = parts[i];
    const design::SkeletonLink& l = robot.links[i];
    const mesh::MeshReport rep = mesh::checkMesh(p.mesh_W);
    EXPECT_TRUE(rep.watertight()) << l.name << ": " << ::testing::PrintToString(rep.problems());
    EXPECT_EQ(rep.components, 1) << l.name;
    EXPECT_NEAR(p.volume_m3, rep.signed_volume_m3, 1e-15);
    // Every segment point is in the printed solid or in a cut (bay or cavity).
    for (int k = 0; k < 21; ++k) {  // interior samples (the ends lie on end faces)
      const Vec3 q = l.startW() + ((k + 0.5) / 21.0) * (l.endW() - l.startW());
      bool in_cut = false;
      for (const auto& c : p.cuts) in_cut = in_cut || c.contains(q);
      EXPECT_TRUE(in_cut || mesh::insideMesh(p.mesh_W, q)) << l.name << " sample " << k;
    }
    // Link frame copy.
    ASSERT_EQ(p.mesh_L.numVertices(), p.mesh_W.numVertices());
    EXPECT_LT((p.mesh_L.V.rowwise() + l.p_WJ.transpose() - p.mesh_W.V).cwiseAbs().maxCoeff(),
              1e-15);
  }
  // Bays: torso 4 shoulders, upper and lower legs one each, feet none.
  int total = 0;
  for (size_t i = 0; i < parts.size(); ++i) {
    const auto& l = robot.links[i];
    const size_t expect = l.kind == "torso" ? 4 : l.leg_link_index < 2 ? 1 : 0;
    EXPECT_EQ(parts[i].bays.size(), expect) << l.name;
    total += static_cast<int>(parts[i].bays.size());
  }
  EXPECT_EQ(total, robot.numMotorJoints());
}

TEST(PartsLink, BaysHoldTheServoWithTheShaftOnTheJointAxis) {
  const auto& robot = beetleSpec();
  const Vec3& s = robot.motor.size_m;
  for (const design::LinkPart& p : beetleParts())
    for (const design::MotorBay& b : p.bays) {
      EXPECT_GE(b.cavity.volumeM3(), s.prod()) << b.joint_name;
      // All servo corners are in the cavity and not in the printed solid.
      for (int c = 0; c < 8; ++c) {
        const Vec3 x(c & 1 ? 0.5 : -0.5, c & 2 ? 0.5 : -0.5, c & 4 ? 0.5 : -0.5);
        const Vec3 q = b.servo.frame.apply(x.cwiseProduct(s));
        EXPECT_TRUE(b.cavity.contains(q, -1e-6)) << b.joint_name << " corner " << c;
        EXPECT_FALSE(mesh::insideMesh(p.mesh_W, q)) << b.joint_name << " corner " << c;
      }
      const auto& child = robot.links[static_cast<size_t>(b.child_link)];
      EXPECT_LT((b.axis_W - child.axis_W.normalized()).norm(), 1e-12);
      // The shaft line (p_WShaft + t axis) passes through the servo body's top face.
      const Vec3 x = b.servo.frame.R_WF.transpose() * (child.p_WJ - b.servo.frame.p_WF);
      EXPECT_LT(std::abs(x.y()), 1e-12);
      EXPECT_LT(std::abs(x.x()), 0.5 * s.x());
    }
}

TEST(PartsLink, PilotHolesDoNotScaleWithTheLink) {
  const auto& robot = beetleSpec();
  const int li = robot.linkIndex("front_left_lower_leg");
  ASSERT_GE(li, 0);
  const design::RobotSpec longer = lengthened(robot, li, 0.05);
  for (design::ScrewSize screw : {design::ScrewSize::kM2, design::ScrewSize::kM3}) {
    design::LinkPartOptions o;
    o.screw = screw;
    const design::LinkPart a = design::buildLinkPart(robot, li, o);
    const design::LinkPart b = design::buildLinkPart(longer, li, o);
    EXPECT_GT(b.volume_m3, a.volume_m3 + 0.04 * 0.04 * 0.045);
    ASSERT_EQ(a.holes.size(), 4u);
    ASSERT_EQ(a.holes.size(), b.holes.size());
    for (size_t h = 0; h < a.holes.size(); ++h) {
      EXPECT_EQ(a.holes[h].diameter_m, design::pilotDiameterM(screw));
      EXPECT_EQ(a.holes[h].diameter_m, b.holes[h].diameter_m);
      // Same offset from the bay (in the servo frame).
      const auto& fa = a.bays[0].servo.frame;
      const auto& fb = b.bays[0].servo.frame;
      const Vec3 xa = fa.R_WF.transpose() * (a.holes[h].p_W - fa.p_WF);
      const Vec3 xb = fb.R_WF.transpose() * (b.holes[h].p_W - fb.p_WF);
      EXPECT_LT((xa - xb).norm(), 1e-12);
    }
    // The mesh has the hole: empty inside 0.9 r of its axis, solid just outside it.
    for (const design::LinkPart* p : {&a, &b})
      for (const design::PilotHole& h : p->holes) {
        const Vec3 mid = h.p_W + 0.5 * h.depth_m * h.drill_W;
        const Vec3 e = mesh::frameWithZAxis(Vec3::Zero(), h.drill_W).R_WF.col(0);
        const double r = 0.5 * h.diameter_m;
        EXPECT_FALSE(mesh::insideMesh(p->mesh_W, mid));
        EXPECT_FALSE(mesh::insideMesh(p->mesh_W, mid + 0.9 * r * e));
        EXPECT_TRUE(mesh::insideMesh(p->mesh_W, mid + 1.3 * r * e));
        EXPECT_TRUE(mesh::insideMesh(p->mesh_W, mid - 1.3 * r * e));
      }
  }
}

TEST(PartsLink, HollowBeamIsLighterAndStillClosed) {
  const auto& robot = beetleSpec();
  const int li = robot.linkIndex("rear_right_foot");
  design::LinkPartOptions o;
  const design::LinkPart solid = design::buildLinkPart(robot, li, o);
  o.beam_wall_m = 0.003;
  const design::LinkPart hollow = design::buildLinkPart(robot, li, o);
  const auto& l = robot.links[static_cast<size_t>(li)];
  const double cavity = (l.length_m - 0.006) * std::pow(l.width_m - 0.006, 2);
  EXPECT_NEAR(solid.volume_m3 - hollow.volume_m3, cavity, 1e-12);
  EXPECT_TRUE(mesh::checkMesh(hollow.mesh_W).watertight());
  o.beam_wall_m = 0.5 * l.width_m;
  EXPECT_THROW(design::buildLinkPart(robot, li, o), Error);
  o.beam_wall_m = 0;
  o.wall_m = -1;
  EXPECT_THROW(design::buildLinkPart(robot, li, o), Error);
}
