// SpacetimeProblem: exact derivatives of every term and constraint against central finite
// differences on random states (three built-in robots, a few frames), Hessian assembly, layout.
#include "motion/spacetime/spacetime_problem.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <set>

#include "core/error.h"
#include "design/robot_spec.h"
#include "motion/spacetime/spacetime_feet.h"
#include "test_gait_plans.h"

namespace skinbot::motion {
namespace {

struct Fixture {
  design::RobotSpec robot;
  physics::multibody::Model model;
  GaitPlan plan;
};

Fixture load(const std::string& name, const std::string& gait, int frames) {
  Fixture f;
  f.robot = design::loadRobot(design::dataDir() / "robots" / name / "robot.toml", false);
  f.model = design::toMultibodyModel(f.robot);
  test::TestGait t;
  t.gait = gait;
  t.frames = frames;
  t.timestep_s = 0.05;  // long steps so a few frames cover stance switches
  f.plan = test::makeTestPlan(f.robot, t);
  f.plan.periodic = true;
  return f;
}

MatX denseJacobian(SpacetimeProblem& p, const VecX& x) {
  const NlpSizes s = p.sizes();
  std::vector<int> r, c;
  p.jacobianStructure(r, c);
  VecX v(s.jac_nnz);
  EXPECT_TRUE(p.jacobianValues(x, true, v));
  MatX J = MatX::Zero(s.m, s.n);
  for (int k = 0; k < s.jac_nnz; ++k) J(r[k], c[k]) += v(k);
  return J;
}

VecX evalG(SpacetimeProblem& p, const VecX& x) {
  VecX g(p.sizes().m);
  EXPECT_TRUE(p.constraints(x, true, g));
  return g;
}

double evalF(SpacetimeProblem& p, const VecX& x) {
  double f = 0;
  EXPECT_TRUE(p.objective(x, true, f));
  return f;
}

VecX randomPoint(SpacetimeProblem& p, const Fixture& f, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  VecX x = p.initialGuess(design::restConfiguration(f.robot));
  for (int i = 0; i < x.size(); ++i) x(i) += 0.05 * u(rng);
  for (int i = 0; i < p.frames(); ++i)
    for (int k = 0; k < static_cast<int>(f.plan.feet.size()); ++k)
      if (p.wrenchOffset(i, k) >= 0) x.segment<6>(p.wrenchOffset(i, k)) += 3.0 * VecX::Random(6);
  return x;
}

void checkDerivatives(SpacetimeProblem& p, const VecX& x, const std::string& what) {
  const NlpSizes s = p.sizes();
  const double h = 1e-6;
  // Constraint Jacobian.
  const MatX J = denseJacobian(p, x);
  MatX J_fd(s.m, s.n);
  VecX grad_fd(s.n);
  for (int j = 0; j < s.n; ++j) {
    VecX xp = x, xm = x;
    xp(j) += h;
    xm(j) -= h;
    J_fd.col(j) = (evalG(p, xp) - evalG(p, xm)) / (2 * h);
    grad_fd(j) = (evalF(p, xp) - evalF(p, xm)) / (2 * h);
  }
  for (int r = 0; r < s.m; ++r) {
    const double scale = 1.0 + J_fd.row(r).lpNorm<Eigen::Infinity>();
    EXPECT_LT((J.row(r) - J_fd.row(r)).lpNorm<Eigen::Infinity>(), 1e-5 * scale)
        << what << ": row " << r << " " << p.constraintName(r);
  }
  // Gradient.
  VecX grad(s.n);
  ASSERT_TRUE(p.gradient(x, true, grad));
  EXPECT_LT((grad - grad_fd).lpNorm<Eigen::Infinity>(),
            1e-5 * (1.0 + grad_fd.lpNorm<Eigen::Infinity>()))
      << what;
  // Residual Jacobian against differences of the residuals; Hessian = 2 J_r^T J_r.
  VecX r0;
  std::vector<int> rr, rc;
  std::vector<double> rv;
  p.residuals(x, r0, rr, rc, rv);
  MatX Jr = MatX::Zero(r0.size(), s.n);
  for (size_t k = 0; k < rr.size(); ++k) Jr(rr[k], rc[k]) += rv[k];
  EXPECT_NEAR(r0.squaredNorm(), evalF(p, x), 1e-12 * (1 + r0.squaredNorm()));
  for (int j = 0; j < s.n; j += 3) {
    VecX xp = x, xm = x, rp, rm;
    xp(j) += h;
    xm(j) -= h;
    std::vector<int> a, b;
    std::vector<double> c;
    p.residuals(xp, rp, a, b, c);
    p.residuals(xm, rm, a, b, c);
    const VecX col = (rp - rm) / (2 * h);
    EXPECT_LT((Jr.col(j) - col).lpNorm<Eigen::Infinity>(),
              1e-5 * (1.0 + col.lpNorm<Eigen::Infinity>()))
        << what << ": residual column " << j;
  }
  std::vector<int> hr, hc;
  p.hessianStructure(hr, hc);
  ASSERT_EQ(static_cast<int>(hr.size()), s.hess_nnz);
  VecX hv(s.hess_nnz);
  ASSERT_TRUE(p.hessianValues(x, true, 0.7, VecX::Zero(s.m), hv));
  MatX H = MatX::Zero(s.n, s.n);
  for (int k = 0; k < s.hess_nnz; ++k) {
    ASSERT_GE(hr[k], hc[k]);
    H(hr[k], hc[k]) += hv(k);
  }
  const MatX H_ref = (2 * 0.7 * Jr.transpose() * Jr).triangularView<Eigen::Lower>();
  EXPECT_LT((H - H_ref).lpNorm<Eigen::Infinity>(), 1e-9 * (1 + H_ref.lpNorm<Eigen::Infinity>()))
      << what;
}

class SpacetimeDerivatives : public ::testing::TestWithParam<std::string> {};

TEST_P(SpacetimeDerivatives, EveryTermAndConstraintMatchesCentralDifferences) {
  const Fixture f = load(GetParam(), "trot", 6);
  std::mt19937 rng(3);
  SpacetimeInputs in;
  const int nx = 6 + f.model.numJoints();
  for (int i = 0; i < f.plan.frames; ++i) in.follow.push_back(0.01 * VecX::Random(nx));
  in.external.resize(f.plan.frames);
  in.external[2].resize(f.model.numLinks());
  in.external[2][1].force_W = Vec3(1.0, -2.0, 0.5);
  in.external[2][1].p_LP = Vec3(0.01, 0.0, 0.0);
  SpacetimeOptions o;
  o.orientation_window_s = 0.05;
  SpacetimeProblem p(f.model, f.plan, feetFromRobot(f.robot, f.plan), o, in);
  // Every family is present.
  std::set<std::string> names;
  for (int r = 0; r < p.sizes().m; ++r) {
    const std::string n = p.constraintName(r);
    names.insert(n.substr(0, n.find(' ')));
  }
  for (const char* family :
       {"ground", "no_slide", "root_dynamics", "cop", "friction", "servo_speed", "periodic",
        "motor_torque"})
    EXPECT_TRUE(names.count(family)) << family;
  const VecX x = randomPoint(p, f, rng);
  for (const auto& [name, value] : p.objectiveTerms(x)) EXPECT_GT(value, 0.0) << name;
  checkDerivatives(p, x, GetParam());
}

TEST_P(SpacetimeDerivatives, KinematicOnlyMatchesCentralDifferences) {
  const Fixture f = load(GetParam(), "walk", 5);
  std::mt19937 rng(5);
  SpacetimeOptions o;
  o.kinematic_only = true;
  SpacetimeProblem p(f.model, f.plan, feetFromRobot(f.robot, f.plan), o);
  EXPECT_EQ(p.numVariables(), 5 * p.frameSize());  // no wrenches
  bool has_com_polygon = false;
  for (int r = 0; r < p.sizes().m; ++r) {
    EXPECT_EQ(p.constraintName(r).find("root_dynamics"), std::string::npos);
    has_com_polygon |= p.constraintName(r).find("com_polygon") == 0;
  }
  EXPECT_TRUE(has_com_polygon);
  checkDerivatives(p, randomPoint(p, f, rng), GetParam() + " kinematic");
}

INSTANTIATE_TEST_SUITE_P(BuiltInRobots, SpacetimeDerivatives,
                         ::testing::Values("beetle", "monster", "lizard"));

TEST(SpacetimeProblem, InitialGuessPutsTheRestPoseOnTheComTarget) {
  const Fixture f = load("beetle", "trot", 8);
  SpacetimeProblem p(f.model, f.plan, feetFromRobot(f.robot, f.plan), {});
  const VecX x = p.initialGuess(design::restConfiguration(f.robot));
  for (int i : {0, 4, 7}) {
    const SpacetimeFrame fr = p.frame(x, i);
    EXPECT_LT((fr.com - f.plan.p_WCom[i]).norm(), 1e-12);
    // The rest soles sit on the ground.
    for (const Vec3& s : fr.p_WSole) EXPECT_NEAR(s.z(), 0.0, 1e-9);
  }
}

TEST(SpacetimeProblem, ConstraintCurvatureAddsAPositiveSemiDefiniteTerm) {
  const Fixture f = load("beetle", "trot", 5);
  SpacetimeOptions o;
  o.constraint_curvature = true;
  SpacetimeProblem p(f.model, f.plan, feetFromRobot(f.robot, f.plan), o);
  std::mt19937 rng(9);
  const VecX x1 = randomPoint(p, f, rng), x2 = randomPoint(p, f, rng);
  const NlpSizes s = p.sizes();
  const VecX lambda = VecX::Random(s.m);
  std::vector<int> hr, hc;
  p.hessianStructure(hr, hc);
  VecX v(s.hess_nnz);
  ASSERT_TRUE(p.hessianValues(x1, true, 1.0, lambda, v));
  ASSERT_TRUE(p.hessianValues(x2, true, 1.0, lambda, v));  // one SR1 update from x1 to x2
  MatX H = MatX::Zero(s.n, s.n);
  for (int k = 0; k < s.hess_nnz; ++k) H(hr[k], hc[k]) += v(k);
  VecX r;
  std::vector<int> rr, rc;
  std::vector<double> rv;
  p.residuals(x2, r, rr, rc, rv);
  MatX Jr = MatX::Zero(r.size(), s.n);
  for (size_t k = 0; k < rr.size(); ++k) Jr(rr[k], rc[k]) += rv[k];
  MatX D = H - MatX((2.0 * Jr.transpose() * Jr).triangularView<Eigen::Lower>());
  D = MatX(D.triangularView<Eigen::Lower>()) +
      MatX(D.triangularView<Eigen::StrictlyLower>()).transpose();
  const VecX eig = Eigen::SelfAdjointEigenSolver<MatX>(D).eigenvalues();
  EXPECT_GT(eig.maxCoeff(), 1e-9);                    // the update did something
  EXPECT_GT(eig.minCoeff(), -1e-9 * eig.maxCoeff());  // and only its positive part entered
}

TEST(SpacetimeProblem, RejectsMismatchedInputs) {
  const Fixture f = load("beetle", "trot", 6);
  std::vector<SpacetimeFoot> feet = feetFromRobot(f.robot, f.plan);
  SpacetimeInputs in;
  in.follow.resize(3);
  EXPECT_THROW(SpacetimeProblem(f.model, f.plan, feet, {}, in), Error);
  feet.pop_back();
  EXPECT_THROW(SpacetimeProblem(f.model, f.plan, feet, {}), Error);
}

}  // namespace
}  // namespace skinbot::motion
