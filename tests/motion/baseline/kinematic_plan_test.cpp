// The kinematic-only baseline: converges on a beetle walk with the stance soles on the ground,
// not sliding, and the COM's ground projection inside the support polygon; no dynamics.
#include "motion/baseline/kinematic_plan.h"

#include <gtest/gtest.h>

#include <cmath>

#include "../spacetime/test_gait_plans.h"
#include "design/robot_spec.h"
#include "motion/spacetime/spacetime_feet.h"

namespace skinbot::motion {
namespace {

TEST(KinematicPlan, BeetleWalkKeepsTheComOverTheSupport) {
  const auto robot =
      design::loadRobot(design::dataDir() / "robots" / "beetle" / "robot.toml", false);
  const auto model = design::toMultibodyModel(robot);
  test::TestGait t;
  t.gait = "walk";
  t.frames = 51;
  t.timestep_s = 0.02;
  t.cycle_s = 1.0;
  const GaitPlan plan = test::makeTestPlan(robot, t);
  const auto feet = feetFromRobot(robot, plan);
  const SpacetimeResult r = planKinematicOnly(model, plan, feet, design::restConfiguration(robot));
  ASSERT_TRUE(r.success) << r.status;
  EXPECT_LT(r.max_constraint_violation, 1e-6);
  for (int i = 0; i < plan.frames; ++i) {
    EXPECT_GT(r.cop_margin_m[i], -1e-6) << "frame " << i;  // COM projection inside
    for (size_t k = 0; k < feet.size(); ++k) {
      if (!plan.feet[k].stance[i]) continue;
      EXPECT_LT(std::abs(r.p_WSole[i][k].z()), 1e-3);
      if (i > 0 && plan.feet[k].stance[i - 1]) {
        EXPECT_LT((r.p_WSole[i][k] - r.p_WSole[i - 1][k]).head<2>().norm(), 1e-6);  // no slide
      }
    }
    for (const Vec6& w : r.wrenches[i]) EXPECT_EQ(w.norm(), 0.0);  // no forces in the baseline
  }
  // The COM follows its target (the plan moves 0.25 m forward).
  EXPECT_NEAR(r.com.back().x() - r.com.front().x(),
              plan.p_WCom.back().x() - plan.p_WCom.front().x(), 0.02);
  for (const auto& [name, value] : r.objective_terms)
    if (name == "torque") EXPECT_EQ(value, 0.0);
}

}  // namespace
}  // namespace skinbot::motion
