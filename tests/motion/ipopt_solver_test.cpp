#include "motion/ipopt_solver.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace skinbot::motion {
namespace {

/// Hock-Schittkowski problem 71 (Ipopt's own example), exact Hessian, dense lower triangle.
class Hs71 : public NlpProblem {
 public:
  NlpSizes sizes() const override { return {4, 2, 8, 10}; }
  void bounds(Eigen::Ref<VecX> xl, Eigen::Ref<VecX> xu, Eigen::Ref<VecX> gl,
              Eigen::Ref<VecX> gu) const override {
    xl.setConstant(1.0);
    xu.setConstant(5.0);
    gl << 25.0, 40.0;
    gu << kNlpInfinity, 40.0;
  }
  void initialPoint(Eigen::Ref<VecX> x0) const override { x0 << 1.0, 5.0, 5.0, 1.0; }
  bool objective(const Eigen::Ref<const VecX>& x, bool, double& f) override {
    f = x(0) * x(3) * (x(0) + x(1) + x(2)) + x(2);
    return true;
  }
  bool gradient(const Eigen::Ref<const VecX>& x, bool, Eigen::Ref<VecX> g) override {
    g << x(0) * x(3) + x(3) * (x(0) + x(1) + x(2)), x(0) * x(3), x(0) * x(3) + 1.0,
        x(0) * (x(0) + x(1) + x(2));
    return true;
  }
  bool constraints(const Eigen::Ref<const VecX>& x, bool, Eigen::Ref<VecX> g) override {
    g << x.prod(), x.squaredNorm();
    return true;
  }
  void jacobianStructure(std::vector<int>& r, std::vector<int>& c) const override {
    r = {0, 0, 0, 0, 1, 1, 1, 1};
    c = {0, 1, 2, 3, 0, 1, 2, 3};
  }
  bool jacobianValues(const Eigen::Ref<const VecX>& x, bool, Eigen::Ref<VecX> v) override {
    v << x(1) * x(2) * x(3), x(0) * x(2) * x(3), x(0) * x(1) * x(3), x(0) * x(1) * x(2), 2 * x(0),
        2 * x(1), 2 * x(2), 2 * x(3);
    return true;
  }
  void hessianStructure(std::vector<int>& r, std::vector<int>& c) const override {
    r.clear();
    c.clear();
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j <= i; ++j) r.push_back(i), c.push_back(j);
  }
  bool hessianValues(const Eigen::Ref<const VecX>& x, bool, double s,
                     const Eigen::Ref<const VecX>& l, Eigen::Ref<VecX> v) override {
    Eigen::Matrix4d H = Eigen::Matrix4d::Zero();
    H(0, 0) = s * 2 * x(3);
    H(1, 0) = s * x(3);
    H(2, 0) = s * x(3);
    H(3, 0) = s * (2 * x(0) + x(1) + x(2));
    H(3, 1) = s * x(0);
    H(3, 2) = s * x(0);
    // Product constraint: d2(x0 x1 x2 x3) / dxi dxj = product of the other two.
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < i; ++j) {
        double p = 1;
        for (int k = 0; k < 4; ++k)
          if (k != i && k != j) p *= x(k);
        H(i, j) += l(0) * p;
      }
    for (int i = 0; i < 4; ++i) H(i, i) += l(1) * 2;
    int k = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j <= i; ++j) v(k++) = H(i, j);
    return true;
  }
};

/// x in R^2 inside the unit disc and on the far side of x0 + x1 >= 3: no feasible point.
class InfeasibleDisc : public NlpProblem {
 public:
  NlpSizes sizes() const override { return {2, 2, 4, 2}; }
  void bounds(Eigen::Ref<VecX> xl, Eigen::Ref<VecX> xu, Eigen::Ref<VecX> gl,
              Eigen::Ref<VecX> gu) const override {
    xl.setConstant(-kNlpInfinity);
    xu.setConstant(kNlpInfinity);
    gl << -kNlpInfinity, 3.0;
    gu << 1.0, kNlpInfinity;
  }
  void initialPoint(Eigen::Ref<VecX> x0) const override { x0 << 0.1, 0.2; }
  bool objective(const Eigen::Ref<const VecX>& x, bool, double& f) override {
    f = x.squaredNorm();
    return true;
  }
  bool gradient(const Eigen::Ref<const VecX>& x, bool, Eigen::Ref<VecX> g) override {
    g = 2 * x;
    return true;
  }
  bool constraints(const Eigen::Ref<const VecX>& x, bool, Eigen::Ref<VecX> g) override {
    g << x.squaredNorm(), x.sum();
    return true;
  }
  void jacobianStructure(std::vector<int>& r, std::vector<int>& c) const override {
    r = {0, 0, 1, 1};
    c = {0, 1, 0, 1};
  }
  bool jacobianValues(const Eigen::Ref<const VecX>& x, bool, Eigen::Ref<VecX> v) override {
    v << 2 * x(0), 2 * x(1), 1.0, 1.0;
    return true;
  }
  void hessianStructure(std::vector<int>& r, std::vector<int>& c) const override {
    r = {0, 1};
    c = {0, 1};
  }
  bool hessianValues(const Eigen::Ref<const VecX>&, bool, double s, const Eigen::Ref<const VecX>& l,
                     Eigen::Ref<VecX> v) override {
    v.setConstant(2 * s + 2 * l(0));
    return true;
  }
};

TEST(IpoptSolver, SolvesHockSchittkowski71) {
  Hs71 problem;
  const IpoptResult r = solveWithIpopt(problem);
  ASSERT_TRUE(r.success) << r.status;
  EXPECT_EQ(r.status, "Solve_Succeeded");
  const Eigen::Vector4d expected(1.0, 4.74299963, 3.82114998, 1.37940829);
  EXPECT_LT((r.x - expected).norm(), 1e-6);
  EXPECT_NEAR(r.objective, 17.0140173, 1e-6);
  EXPECT_LT(r.max_constraint_violation, 1e-7);
  EXPECT_GT(r.iterations, 0);
  EXPECT_EQ(r.multipliers.lambda.size(), 2);
}

TEST(IpoptSolver, WarmStartFromTheSolutionTakesFewerIterations) {
  Hs71 problem;
  const IpoptResult cold = solveWithIpopt(problem);
  IpoptOptions warm;
  warm.x_start = cold.x;
  warm.multipliers_start = cold.multipliers;
  const IpoptResult again = solveWithIpopt(problem, warm);
  ASSERT_TRUE(again.success) << again.status;
  EXPECT_LT(again.iterations, cold.iterations);
  EXPECT_LT((again.x - cold.x).norm(), 1e-6);
}

TEST(IpoptSolver, ReportsAnInfeasibleProblem) {
  InfeasibleDisc problem;
  const IpoptResult r = solveWithIpopt(problem);
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.infeasible) << r.status;
  EXPECT_GT(r.max_constraint_violation, 0.1);
}

TEST(IpoptSolver, RejectsAWrongSizedStart) {
  Hs71 problem;
  IpoptOptions o;
  o.x_start = VecX::Ones(3);
  EXPECT_THROW(solveWithIpopt(problem, o), Error);
}

}  // namespace
}  // namespace skinbot::motion
