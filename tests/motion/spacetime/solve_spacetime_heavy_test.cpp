// Larger space-time solves (heavy label): a beetle walk cycle at a fine timestep and a small
// walk and trot of the lizard. Default: 101 frames of the beetle walk (1 s at 10 ms);
// SKINBOT_FULL=1: the 500-frame cycle (2.5 s at 5 ms).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>

#include "design/robot_spec.h"
#include "motion/spacetime/solve_spacetime.h"
#include "motion/spacetime/spacetime_feet.h"
#include "test_gait_plans.h"

namespace skinbot::motion {
namespace {

bool fullSize() {
  const char* f = std::getenv("SKINBOT_FULL");
  return f && std::string(f) == "1";
}

void solveAndCheck(const std::string& name, const test::TestGait& t) {
  const auto robot = design::loadRobot(design::dataDir() / "robots" / name / "robot.toml", false);
  const auto model = design::toMultibodyModel(robot);
  GaitPlan plan = test::makeTestPlan(robot, t);
  const auto feet = feetFromRobot(robot, plan);
  const SpacetimeResult r = solveSpacetime(model, plan, feet, design::restConfiguration(robot));
  double tau_max = 0, fz_sum = 0;
  for (const VecX& tq : r.joint_torques) tau_max = std::max(tau_max, tq.lpNorm<Eigen::Infinity>());
  std::cout << name << " " << t.gait << " " << t.frames << " frames: " << r.status << ", "
            << r.iterations << " iterations, " << r.seconds << " s (derivatives "
            << r.derivative_seconds << " s), max |tau| " << tau_max << " N m\n";
  ASSERT_TRUE(r.success) << r.status;
  for (int i = 0; i < plan.frames; ++i) {
    for (size_t k = 0; k < feet.size(); ++k)
      if (plan.feet[k].stance[i]) EXPECT_LT(std::abs(r.p_WSole[i][k].z()), 1e-3);
    if (i > 0 && i + 1 < plan.frames) {
      EXPECT_GT(r.cop_margin_m[i], -1e-6) << name << " frame " << i;
      for (const Vec6& w : r.wrenches[i]) fz_sum += w(2);
    }
  }
  EXPECT_LT(r.max_root_residual, 1e-6);
  // Over the motion the ground carries the weight on average (the COM height is held).
  const double weight = model.totalMass() * 9.81;
  EXPECT_NEAR(fz_sum / (plan.frames - 2), weight, 0.1 * weight) << name;
}

TEST(SolveSpacetimeHeavy, BeetleWalkCycle) {
  test::TestGait t;
  t.gait = "walk";
  t.cycle_s = fullSize() ? 2.5 : 1.0;
  t.frames = fullSize() ? 500 : 101;
  t.timestep_s = t.cycle_s / (fullSize() ? 500 : 100);
  t.speed_m_s = 0.06;
  solveAndCheck("beetle", t);
}

// The monster (tall legs, 0.225 m COM height without its payload) does not converge yet on
// these hand-made 0.5 s cycles: Ipopt stalls with the root rows violated by ~2e-3 near the end.
TEST(SolveSpacetimeHeavy, LizardWalkAndTrot) {
  test::TestGait t;
  t.frames = 26;
  t.timestep_s = 0.02;
  t.speed_m_s = 0.05;
  for (const char* gait : {"walk", "trot"}) {
    t.gait = gait;
    solveAndCheck("lizard", t);
  }
}

}  // namespace
}  // namespace skinbot::motion
