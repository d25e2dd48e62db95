// assessPlan: the feasibility rules of a plan's check in simulation, each violation named.
#include "motion/feasibility.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace skinbot::motion {
namespace {

struct Case {
  SpacetimeResult plan;
  TrackingResult check;
  GaitPlan gait;
  std::vector<std::string> joints{"hip", "knee"};
  VecX limits = Eigen::Vector2d(1.96, 1.96);
  Case() {
    gait.timestep_s = 0.01;
    gait.frames = 100;
    gait.speed_m_s = 0.05;
    for (int i = 0; i < 100; ++i) {
      VecX q = VecX::Zero(9);
      q(0) = 0.0005 * i;  // 0.0495 m forward
      q(3) = 1;
      plan.q.push_back(q);
      plan.joint_torques.push_back(Eigen::Vector2d(0.5, 1.0));
      TrackedFrame f;
      f.tau_nm = Eigen::Vector2d(0.5, 1.0);
      f.has_cop = true;
      f.cop_margin_m = 0.01;
      f.normal_force_n = 30;
      check.frames.push_back(f);
    }
    check.distance_m = 0.045;
  }
  FeasibilityVerdict verdict() const { return assessPlan(plan, check, gait, joints, limits); }
};

TEST(Feasibility, AGoodCheckIsFeasible) {
  const Case c;
  const auto v = c.verdict();
  EXPECT_TRUE(v.feasible);
  EXPECT_TRUE(v.binding.empty());
}

TEST(Feasibility, ASaturatedMotorIsNamedWithItsFramesAndTheTorqueThePlanAsks) {
  Case c;
  for (int i = 10; i < 20; ++i) c.check.frames[i].tau_nm(1) = -1.96;  // 10% of the frames
  c.plan.joint_torques[15](1) = 2.6;
  const auto v = c.verdict();
  EXPECT_FALSE(v.feasible);
  ASSERT_EQ(v.binding.size(), 1u);
  EXPECT_EQ(v.binding[0].kind, "motor");
  EXPECT_EQ(v.binding[0].name, "knee");
  EXPECT_EQ(v.binding[0].frames.size(), 10u);
  EXPECT_EQ(v.binding[0].frames.front(), 10);
  EXPECT_NEAR(v.binding[0].amount, 0.1, 1e-12);
  EXPECT_NE(v.binding[0].relax.find("2.6 N·m"), std::string::npos) << v.binding[0].relax;
  // 5% is still allowed.
  for (int i = 15; i < 20; ++i) c.check.frames[i].tau_nm(1) = 1.0;
  EXPECT_TRUE(c.verdict().feasible);
}

TEST(Feasibility, CopOutsideContactAndDistanceAreEachBinding) {
  Case c;
  c.check.frames[40].cop_margin_m = -0.004;
  c.check.frames[41].cop_margin_m = -0.002;
  c.check.frames[60].unscheduled_contacts = 3;
  c.check.distance_m = 0.02;  // 60% short
  const auto v = c.verdict();
  EXPECT_FALSE(v.feasible);
  ASSERT_EQ(v.binding.size(), 3u);
  EXPECT_EQ(v.binding[0].kind, "cop");
  EXPECT_EQ(v.binding[0].frames, (std::vector<int>{40, 41}));
  EXPECT_NEAR(v.binding[0].amount, 0.004, 1e-12);
  EXPECT_EQ(v.binding[1].kind, "contact");
  EXPECT_EQ(v.binding[1].frames, std::vector<int>{60});
  EXPECT_EQ(v.binding[2].kind, "distance");
  EXPECT_NEAR(v.binding[2].amount, (0.0495 - 0.02) / 0.0495, 1e-9);
}

TEST(Feasibility, AFailedSimulationIsBindingAndSizesAreChecked) {
  Case c;
  c.check.failure = "a skin tetrahedron inverted at frame 50";
  const auto v = c.verdict();
  EXPECT_FALSE(v.feasible);
  EXPECT_EQ(v.binding.front().kind, "simulation");
  EXPECT_THROW(assessPlan(c.plan, c.check, c.gait, c.joints, VecX::Zero(3)), Error);
}

}  // namespace
}  // namespace skinbot::motion
