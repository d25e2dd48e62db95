// The skin's load on the skeleton (motion/alternation/skin_load): force balances of the
// two-link skinned leg of the coupling tests at rest, against the motor torque and gravity.
#include "motion/alternation/skin_load.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/error.h"
#include "physics/coupling/coupled_step.h"
#include "physics/coupling/leg_fixture.h"
#include "physics/multibody/data.h"
#include "physics/multibody/forward_kinematics.h"

namespace skinbot::motion {
namespace {
namespace cp = physics::coupling;
namespace mb = physics::multibody;

/// Each sleeve vertex follows the link it lies along (the knee at x = 0.1).
VecXi vertexLinks(const cp::CoupledModel& m) {
  VecXi vl(m.skin.numVertices());
  for (int i = 0; i < vl.size(); ++i) vl(i) = m.skin.rest.V(i, 0) < 0.1 ? 0 : 1;
  return vl;
}

/// Loads summed in world axes: total force (N) and moment about the world origin (N·m).
std::pair<Vec3, Vec3> worldTotal(const mb::Model& model, const VecX& q,
                                 const std::vector<LinkLoad>& loads) {
  const auto w = loadsAsWrenches(model, q, loads);
  mb::Data d(model);
  mb::forwardKinematics(model, d, q);
  Vec3 f = Vec3::Zero(), m = Vec3::Zero();
  for (size_t k = 0; k < w.size(); ++k) {
    f += w[k].force_W;
    m += w[k].torque_W + d.p_WL[k].cross(w[k].force_W);
  }
  return {f, m};
}

TEST(SkinLoad, HangingSkinWeighsOnTheLinksAndNothingBeyondItsLumpedWeight) {
  test::Fixture f = test::legFixture(false, true, false, 5e5);
  f.model.servo.kp_nm_per_rad = 200;
  f.model.servo.kd_nms_per_rad = 2;
  f.model.skin.rayleigh_alpha_per_s = 0;
  cp::CoupledData d(f.model, f.q0);
  cp::Actuation act;
  act.drive = {cp::JointDrive::kServo};
  act.target_rad = VecX::Zero(1);
  for (int s = 0; s < 200; ++s) cp::coupledStep(f.model, d, act);
  const VecXi vl = vertexLinks(f.model);
  const double weight = f.model.skin.total_mass_kg * 9.81;
  // Without the lumped weight: the glue carries the skin's whole weight, downwards.
  const auto [force, moment] = worldTotal(f.model.skeleton, d.q, skinLinkLoads(f.model, d, vl, {}));
  EXPECT_NEAR(force.z(), -weight, 0.03 * weight);
  EXPECT_NEAR(force.x(), 0.0, 0.03 * weight);
  // Its moment about the world origin is that of the weight at the skin's COM (x = 0.1 m).
  EXPECT_NEAR(moment.y(), 0.1 * weight, 0.05 * 0.1 * weight);
  // With the weight lumped into the links (half the sleeve on each), what is left is small.
  std::vector<LumpedSkin> lumped(2);
  double m0 = 0, m1 = 0;
  Vec3 c0 = Vec3::Zero(), c1 = Vec3::Zero();
  for (int i = 0; i < vl.size(); ++i) {
    const double m = f.model.skin.vertex_mass_kg(i);
    const Vec3 p = f.model.skin.rest.V.row(i).transpose();
    if (vl(i) == 0) {
      m0 += m;
      c0 += m * p;
    } else {
      m1 += m;
      c1 += m * (p - Vec3(0.1, 0, 0));  // link 1's frame is at the knee
    }
  }
  lumped[0] = {m0, c0 / m0};
  lumped[1] = {m1, c1 / m1};
  const auto [rest_f, rest_m] =
      worldTotal(f.model.skeleton, d.q, skinLinkLoads(f.model, d, vl, lumped));
  EXPECT_LT(rest_f.norm(), 0.03 * weight);
  EXPECT_LT(rest_m.norm(), 0.05 * 0.1 * weight);
}

TEST(SkinLoad, BentSkinResistsTheKneeAsMuchAsTheServoHoldsIt) {
  // No gravity: at rest with the knee bent, the motor's torque is all that holds the skin's
  // elastic resistance, so the skin's moment on the lower link about the knee axis is minus the
  // servo torque, and it opposes the bend.
  test::Fixture f = test::legFixture(false, false, false, 5e5);
  f.model.servo.kp_nm_per_rad = 200;
  f.model.servo.kd_nms_per_rad = 2;
  f.model.skin.rayleigh_alpha_per_s = 5.0;
  cp::CoupledData d(f.model, f.q0);
  cp::Actuation act;
  act.drive = {cp::JointDrive::kServo};
  act.target_rad = VecX::Constant(1, 0.3);
  for (int s = 0; s < 300; ++s) cp::coupledStep(f.model, d, act);
  ASSERT_GT(d.q(0), 0.2);
  const auto loads = skinLinkLoads(f.model, d, vertexLinks(f.model), {});
  const Vec3 axis = f.model.skeleton.links[1].axis_J;  // = link 1's y axis
  const double skin_moment = loads[1].torque_L.dot(axis);
  const double motor = d.tau(0);
  EXPECT_GT(motor, 0.01);  // a real load
  EXPECT_LT(skin_moment, 0.0);
  EXPECT_NEAR(skin_moment, -motor, 0.03 * motor);
}

TEST(SkinLoad, SmoothingAveragesAndKeepsTheEnds) {
  std::vector<std::vector<LinkLoad>> s(3, std::vector<LinkLoad>(1));
  s[0][0].force_L = Vec3(3, 0, 0);
  s[1][0].force_L = Vec3(0, 0, 0);
  s[2][0].force_L = Vec3(0, 6, 0);
  const auto out = smoothLoads(s, 1);
  EXPECT_TRUE(out[0][0].force_L.isApprox(Vec3(1.5, 0, 0)));
  EXPECT_TRUE(out[1][0].force_L.isApprox(Vec3(1, 2, 0)));
  EXPECT_TRUE(out[2][0].force_L.isApprox(Vec3(0, 3, 0)));
  EXPECT_EQ(smoothLoads(s, 0)[2][0].force_L, s[2][0].force_L);
}

TEST(SkinLoad, BadSizesAreNamed) {
  test::Fixture f = test::legFixture(false, true, false);
  cp::CoupledData d(f.model, f.q0);
  try {
    skinLinkLoads(f.model, d, VecXi::Zero(3), {});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("vertex_link"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace skinbot::motion
