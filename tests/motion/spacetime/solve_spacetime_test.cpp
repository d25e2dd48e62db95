// solveSpacetime on a small beetle trot: converges, stance soles on the ground, COP inside the
// support polygon, momentum rows satisfied; a warm start from the solution is fast.
#include "motion/spacetime/solve_spacetime.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "design/robot_spec.h"
#include "motion/spacetime/spacetime_feet.h"
#include "test_gait_plans.h"

namespace skinbot::motion {
namespace {

struct Case {
  design::RobotSpec robot;
  physics::multibody::Model model;
  GaitPlan plan;
  std::vector<SpacetimeFoot> feet;
};

Case beetle(const std::string& gait, int frames) {
  Case c;
  c.robot = design::loadRobot(design::dataDir() / "robots" / "beetle" / "robot.toml", false);
  c.model = design::toMultibodyModel(c.robot);
  test::TestGait t;
  t.gait = gait;
  t.frames = frames;
  t.timestep_s = 0.02;
  t.cycle_s = 0.5;
  c.plan = test::makeTestPlan(c.robot, t);
  c.feet = feetFromRobot(c.robot, c.plan);
  return c;
}

void expectPlanIsFeasible(const Case& c, const SpacetimeResult& r) {
  ASSERT_EQ(static_cast<int>(r.q.size()), c.plan.frames);
  for (int i = 0; i < c.plan.frames; ++i) {
    for (size_t k = 0; k < c.feet.size(); ++k) {
      if (!c.plan.feet[k].stance[i]) continue;
      EXPECT_LT(std::abs(r.p_WSole[i][k].z()), 1e-3) << "frame " << i << " foot " << k;
    }
    if (i > 0 && i + 1 < c.plan.frames) {
      // Interior frames carry forces: the COP lies inside the scheduled support polygon.
      EXPECT_GT(r.cop_margin_m[i], -1e-6) << "frame " << i;
    }
  }
  EXPECT_LT(r.max_root_residual, 1e-6);
  EXPECT_LT(r.max_constraint_violation, 1e-6);
}

TEST(SolveSpacetime, BeetleTrotConverges) {
  const Case c = beetle("trot", 51);  // ~1 s at 0.02 s
  const SpacetimeResult r =
      solveSpacetime(c.model, c.plan, c.feet, design::restConfiguration(c.robot));
  std::cout << "beetle trot 51 frames: " << r.status << ", " << r.iterations << " iterations, "
            << r.seconds << " s (derivatives " << r.derivative_seconds << " s), objective "
            << r.objective << ", max violation " << r.max_constraint_violation << "\n";
  ASSERT_TRUE(r.success) << r.status;
  expectPlanIsFeasible(c, r);
  // The torques are not trivially zero: the robot carries its weight.
  double tau_max = 0;
  for (const VecX& t : r.joint_torques) tau_max = std::max(tau_max, t.lpNorm<Eigen::Infinity>());
  EXPECT_GT(tau_max, 0.01);

  // The next round (follow term on, targets moved by a smooth 0.02 rad wave in the joints),
  // warm-started from this solution: converges in fewer iterations than the cold call.
  SpacetimeInputs next;
  SpacetimeProblem layout(c.model, c.plan, c.feet, {});
  const int nx = layout.frameSize();
  for (int i = 0; i < c.plan.frames; ++i) {
    VecX target = r.x.segment(layout.frameOffset(i), nx);
    for (int j = 6; j < nx; ++j) target(j) += 0.02 * std::sin(0.1 * i + j);
    next.follow.push_back(target);
  }
  const SpacetimeResult again =
      solveSpacetime(c.model, c.plan, c.feet, design::restConfiguration(c.robot), {}, next, &r);
  std::cout << "warm round: " << again.status << ", " << again.iterations << " iterations, "
            << again.seconds << " s\n";
  ASSERT_TRUE(again.success) << again.status;
  EXPECT_LT(again.iterations, r.iterations);
  EXPECT_GT(again.iterations, 0);  // the targets moved: there was work to do
  expectPlanIsFeasible(c, again);
}

TEST(SolveSpacetime, BeetleTrotConvergesWithTheConstraintCurvatureEstimate) {
  const Case c = beetle("trot", 26);
  SpacetimeSolveOptions o;
  o.problem.constraint_curvature = true;
  const SpacetimeResult r =
      solveSpacetime(c.model, c.plan, c.feet, design::restConfiguration(c.robot), o);
  std::cout << "beetle trot 26 frames, SR1 curvature: " << r.status << ", " << r.iterations
            << " iterations, " << r.seconds << " s\n";
  ASSERT_TRUE(r.success) << r.status;
  expectPlanIsFeasible(c, r);
}


// The motor torque constraints bind: a skin-like external torque resisting every knee (as the
// coupling forces of a stiff skin would) needs more than a lowered knee limit allows in the
// plain solution; with the constraints the plan keeps every knee within the limit, found by
// shifting the load to other joints and the contact forces.
TEST(SolveSpacetime, MotorTorqueLimitsHoldWithAnExternalLoad) {
  Case c = beetle("trot", 26);
  const int n = c.model.numJoints();
  SpacetimeInputs in;
  in.external.assign(static_cast<size_t>(c.plan.frames), {});
  for (auto& e : in.external) {
    e.resize(static_cast<size_t>(c.model.numLinks()));
    for (int L = 1; L < c.model.numLinks(); ++L)
      if (c.model.links[L].joint_name.find("knee") != std::string::npos)
        e[L].torque_W = Vec3(0.0, 0.3, 0.0);  // N·m about the world y axis
  }
  SpacetimeSolveOptions free_opts;
  free_opts.problem.torque_limit_fraction = 0.0;
  const SpacetimeResult loose =
      solveSpacetime(c.model, c.plan, c.feet, design::restConfiguration(c.robot), free_opts, in);
  ASSERT_TRUE(loose.success) << loose.status;
  double knee_max = 0;
  for (const VecX& t : loose.joint_torques)
    for (int j = 0; j < n; ++j)
      if (c.model.links[j + 1].joint_name.find("knee") != std::string::npos)
        knee_max = std::max(knee_max, std::abs(t(j)));
  ASSERT_GT(knee_max, 0.05);
  // Limit the knees to 70% of what the unconstrained plan used.
  const double limit = 0.7 * knee_max;
  for (int j = 0; j < n; ++j)
    if (c.model.links[j + 1].joint_name.find("knee") != std::string::npos)
      c.model.links[j + 1].torque_limit_nm = limit;
  const SpacetimeResult r =
      solveSpacetime(c.model, c.plan, c.feet, design::restConfiguration(c.robot), {}, in);
  std::cout << "knee limit " << limit << " N·m (free plan " << knee_max << "): " << r.status
            << ", " << r.iterations << " iterations\n";
  ASSERT_TRUE(r.success) << r.status;
  expectPlanIsFeasible(c, r);
  for (size_t i = 1; i + 1 < r.joint_torques.size(); ++i)
    for (int j = 0; j < n; ++j)
      EXPECT_LE(std::abs(r.joint_torques[i](j)),
                c.model.links[j + 1].torque_limit_nm * (1 + 1e-6) + 1e-7)
          << "frame " << i << " joint " << c.model.links[j + 1].joint_name;
}

}  // namespace
}  // namespace skinbot::motion
