#include "motion/frame/dense_qp.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "core/error.h"
#include "motion/frame/dense_qp_nlp.h"
#include "motion/frame/random_qp.h"
#include "motion/ipopt_solver.h"

namespace skinbot::motion {
namespace {

IpoptResult solveWithIpoptTight(const DenseQp& qp) {
  DenseQpNlp nlp(qp);
  IpoptOptions o;
  o.tol = 1e-12;
  o.constr_viol_tol = 1e-10;
  o.acceptable_tol = 1e-10;
  o.max_iter = 1000;
  return solveWithIpopt(nlp, o);
}

/// KKT conditions at r: stationarity, primal feasibility, y_in >= 0, complementarity, and the
/// active set agreeing with the multipliers.
void expectKkt(const DenseQp& qp, const QpResult& r, double tol) {
  const VecX& x = r.x;
  const VecX stat = qp.H * x + qp.g - qp.A_eq.transpose() * r.y_eq - qp.A_in.transpose() * r.y_in;
  const double scale = 1 + (qp.H * x).cwiseAbs().maxCoeff() + qp.g.cwiseAbs().maxCoeff();
  EXPECT_LT(stat.cwiseAbs().maxCoeff(), tol * scale) << "stationarity";
  if (qp.A_eq.rows() > 0)
    EXPECT_LT((qp.A_eq * x - qp.b_eq).cwiseAbs().maxCoeff(),
              tol * (1 + qp.b_eq.cwiseAbs().maxCoeff()))
        << "equalities";
  if (qp.A_in.rows() == 0) return;
  const VecX s = qp.A_in * x - qp.b_in;
  const double s_scale = 1 + qp.b_in.cwiseAbs().maxCoeff();
  EXPECT_GT(s.minCoeff(), -tol * s_scale) << "inequalities";
  EXPECT_GE(r.y_in.minCoeff(), 0.0) << "y_in >= 0";
  for (int i = 0; i < qp.A_in.rows(); ++i)
    EXPECT_LT(std::abs(r.y_in(i) * s(i)), tol * s_scale * (1 + r.y_in.cwiseAbs().maxCoeff()))
        << "complementarity of row " << i;
  for (int i : r.active_in) EXPECT_LT(std::abs(s(i)), tol * s_scale) << "active row " << i;
  for (int i = 0; i < qp.A_in.rows(); ++i)
    if (std::find(r.active_in.begin(), r.active_in.end(), i) == r.active_in.end())
      EXPECT_EQ(r.y_in(i), 0.0) << "inactive row " << i;
}

// ---- analytic cases ----

TEST(DenseQp, UnconstrainedMinimumIsMinusHInverseG) {
  DenseQp qp;
  qp.H = (Eigen::Matrix3d() << 4, 1, 0, 1, 3, 1, 0, 1, 2).finished();
  qp.g = Eigen::Vector3d(1, -2, 3);
  const QpResult r = solveDenseQp(qp);
  ASSERT_EQ(r.status, QpStatus::kOptimal) << r.message;
  const VecX expected = -qp.H.ldlt().solve(qp.g);
  EXPECT_LT((r.x - expected).norm(), 1e-14);
  EXPECT_NEAR(r.objective, 0.5 * qp.g.dot(expected), 1e-14);
  EXPECT_TRUE(r.active_in.empty());
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.y_eq.size(), 0);
  EXPECT_EQ(r.y_in.size(), 0);
}

TEST(DenseQp, OneActiveBound) {
  // min 1/2 |x - (2, -1)|^2 s.t. x_0 <= 1, x_1 >= -5: x = (1, -1), y = 1 on the first row.
  DenseQp qp;
  qp.H = MatX::Identity(2, 2);
  qp.g = Eigen::Vector2d(-2, 1);
  qp.A_in = (Eigen::Matrix2d() << -1, 0, 0, 1).finished();
  qp.b_in = Eigen::Vector2d(-1, -5);
  const QpResult r = solveDenseQp(qp);
  ASSERT_EQ(r.status, QpStatus::kOptimal) << r.message;
  EXPECT_NEAR(r.x(0), 1, 1e-14);
  EXPECT_NEAR(r.x(1), -1, 1e-14);
  ASSERT_EQ(r.active_in, std::vector<int>{0});
  EXPECT_NEAR(r.y_in(0), 1, 1e-14);
  EXPECT_EQ(r.y_in(1), 0);
  EXPECT_NEAR(r.objective, 0.5 * (1 + 1) - 2 - 1, 1e-14);
  expectKkt(qp, r, 1e-12);
}

TEST(DenseQp, EqualityOnlyMatchesTheKktSystem) {
  std::mt19937 rng(7);
  DenseQp qp;
  qp.H = randomSpd(6, 50, rng);
  qp.g = randomMatrix(6, 1, rng);
  qp.A_eq = randomMatrix(3, 6, rng);
  qp.b_eq = randomMatrix(3, 1, rng);
  MatX K = MatX::Zero(9, 9);
  K.topLeftCorner(6, 6) = qp.H;
  K.topRightCorner(6, 3) = -qp.A_eq.transpose();
  K.bottomLeftCorner(3, 6) = qp.A_eq;
  VecX rhs(9);
  rhs << -qp.g, qp.b_eq;
  const VecX sol = K.fullPivLu().solve(rhs);
  const QpResult r = solveDenseQp(qp);
  ASSERT_EQ(r.status, QpStatus::kOptimal) << r.message;
  EXPECT_LT((r.x - sol.head(6)).norm(), 1e-12 * (1 + sol.norm()));
  EXPECT_LT((r.y_eq - sol.tail(3)).norm(), 1e-11 * (1 + sol.norm()));
  EXPECT_EQ(r.iterations, 3);
  expectKkt(qp, r, 1e-12);
}

TEST(DenseQp, KnownTwoDimensionalQp) {
  // min x0^2 + x1^2 - 2 x0 - 5 x1 s.t. x0 + x1 <= 2, x0 - x1 >= -1, x >= 0 (as -x0 - x1 >= -2):
  // the unconstrained minimum (1, 2.5) violates both; the solution is (0.5, 1.5) with both
  // cuts active: 2 x0 - 2 = -y0 + y1, 2 x1 - 5 = -y0 - y1 -> y0 = 1.5, y1 = 0.5.
  DenseQp qp;
  qp.H = 2 * MatX::Identity(2, 2);
  qp.g = Eigen::Vector2d(-2, -5);
  qp.A_in = (MatX(4, 2) << -1, -1, 1, -1, 1, 0, 0, 1).finished();
  qp.b_in = Eigen::Vector4d(-2, -1, 0, 0);
  const QpResult r = solveDenseQp(qp);
  ASSERT_EQ(r.status, QpStatus::kOptimal) << r.message;
  EXPECT_NEAR(r.x(0), 0.5, 1e-14);
  EXPECT_NEAR(r.x(1), 1.5, 1e-14);
  EXPECT_EQ(r.active_in, (std::vector<int>{0, 1}));
  EXPECT_NEAR(r.y_in(0), 1.5, 1e-14);
  EXPECT_NEAR(r.y_in(1), 0.5, 1e-14);
  EXPECT_NEAR(r.objective, 0.25 + 2.25 - 1 - 7.5, 1e-13);
  expectKkt(qp, r, 1e-12);
}

TEST(DenseQp, RedundantEqualityAndDuplicateInequalityRows) {
  // x0 + x1 = 1 given twice (the copy scaled by 2), x0 >= 0.8 given twice.
  DenseQp qp;
  qp.H = MatX::Identity(2, 2);
  qp.g = VecX::Zero(2);
  qp.A_eq = (Eigen::Matrix2d() << 1, 1, 2, 2).finished();
  qp.b_eq = Eigen::Vector2d(1, 2);
  qp.A_in = (Eigen::Matrix2d() << 1, 0, 1, 0).finished();
  qp.b_in = Eigen::Vector2d(0.8, 0.8);
  const QpResult r = solveDenseQp(qp);
  ASSERT_EQ(r.status, QpStatus::kOptimal) << r.message;
  EXPECT_NEAR(r.x(0), 0.8, 1e-14);
  EXPECT_NEAR(r.x(1), 0.2, 1e-14);
  EXPECT_EQ(r.y_eq(1), 0.0);  // the redundant copy carries nothing
  EXPECT_EQ(r.active_in.size(), 1u);
  expectKkt(qp, r, 1e-12);
}

TEST(DenseQp, ScalingAConstraintRowScalesOnlyItsMultiplier) {
  std::mt19937 rng(11);
  DenseQp qp = randomFeasibleQp(12, 2, 20, rng);
  const QpResult a = solveDenseQp(qp);
  ASSERT_EQ(a.status, QpStatus::kOptimal) << a.message;
  ASSERT_FALSE(a.active_in.empty());
  const int row = a.active_in.front();
  qp.A_in.row(row) *= 1e3;
  qp.b_in(row) *= 1e3;
  const QpResult b = solveDenseQp(qp);
  ASSERT_EQ(b.status, QpStatus::kOptimal) << b.message;
  EXPECT_LT((a.x - b.x).norm(), 1e-10 * (1 + a.x.norm()));
  EXPECT_NEAR(b.y_in(row) * 1e3, a.y_in(row), 1e-9 * (1 + a.y_in(row)));
}

TEST(DenseQp, IsDeterministic) {
  std::mt19937 rng(3);
  const DenseQp qp = randomFeasibleQp(40, 5, 80, rng);
  const QpResult a = solveDenseQp(qp), b = solveDenseQp(qp);
  ASSERT_EQ(a.status, QpStatus::kOptimal) << a.message;
  EXPECT_EQ(a.x, b.x);  // bit for bit
  EXPECT_EQ(a.y_in, b.y_in);
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(DenseQp, ReportsTheIterationLimit) {
  std::mt19937 rng(5);
  const DenseQp qp = randomFeasibleQp(20, 0, 40, rng);
  const QpResult full = solveDenseQp(qp);
  ASSERT_EQ(full.status, QpStatus::kOptimal) << full.message;
  ASSERT_GT(full.iterations, 2);
  QpOptions o;
  o.max_iterations = 2;
  const QpResult r = solveDenseQp(qp, o);
  EXPECT_EQ(r.status, QpStatus::kIterationLimit);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_NE(r.message.find("iteration limit 2"), std::string::npos) << r.message;
  EXPECT_EQ(r.x.size(), 20);
}

TEST(DenseQp, StatusNames) {
  EXPECT_STREQ(qpStatusName(QpStatus::kOptimal), "optimal");
  EXPECT_STREQ(qpStatusName(QpStatus::kInfeasible), "infeasible");
  EXPECT_STREQ(qpStatusName(QpStatus::kIterationLimit), "iteration limit");
  EXPECT_STREQ(qpStatusName(QpStatus::kNumerical), "numerical");
}

// ---- against Ipopt ----

TEST(DenseQp, RandomFeasibleQpsAgreeWithIpopt) {
  std::mt19937 rng(2026);
  std::uniform_int_distribution<int> size(5, 60);
  int total_active = 0, total_steps = 0, total_added = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const int n = size(rng);
    const int m_eq = std::uniform_int_distribution<int>(0, n / 3)(rng);
    const int m_in = std::uniform_int_distribution<int>(0, 3 * n)(rng);
    const DenseQp qp = randomFeasibleQp(n, m_eq, m_in, rng);
    SCOPED_TRACE(testing::Message()
                 << "trial " << trial << ": n " << n << ", m_eq " << m_eq << ", m_in " << m_in);
    const QpResult r = solveDenseQp(qp);
    ASSERT_EQ(r.status, QpStatus::kOptimal) << r.message;
    expectKkt(qp, r, 1e-9);
    total_active += static_cast<int>(r.active_in.size());
    total_steps += r.iterations;
    total_added += static_cast<int>(r.active_in.size()) + m_eq;
    const IpoptResult ip = solveWithIpoptTight(qp);
    ASSERT_TRUE(ip.success) << ip.status;
    EXPECT_LT((r.x - ip.x).norm(), 1e-6 * std::max(1.0, ip.x.norm()));
    // Relative to the size of the objective's terms: Ipopt relaxes every bound by 1e-8 (its
    // bound_relax_factor) and stops about 1e-7 outside the feasible set, which lowers its
    // objective by (multiplier x violation) ~ 1e-6 where f is a small difference of large terms.
    const double f_scale = std::max(
        {1.0, std::abs(ip.objective), std::abs(qp.g.dot(ip.x)), 0.5 * ip.x.dot(qp.H * ip.x)});
    EXPECT_LT(std::abs(r.objective - ip.objective), 1e-6 * f_scale);
  }
  EXPECT_GT(total_active, 100);  // the cases exercise the active set, not just equalities
  EXPECT_GT(total_steps, total_added + 50);  // and partial / dual steps that drop constraints
}

TEST(DenseQp, RandomInfeasibleQpsAreInfeasibleForIpoptToo) {
  std::mt19937 rng(99);
  for (int trial = 0; trial < 8; ++trial) {
    const int n = std::uniform_int_distribution<int>(5, 40)(rng);
    const int m_in = std::uniform_int_distribution<int>(n, 3 * n)(rng);
    DenseQp qp = randomFeasibleQp(n, trial % 2 == 0 ? n / 4 : 0, m_in, rng);
    // Hide x_0 >= 1 + c and x_0 <= c (c = the feasible point's x_0 region) among the rows.
    const int i0 = std::uniform_int_distribution<int>(0, m_in - 1)(rng);
    const int i1 = (i0 + 1 + std::uniform_int_distribution<int>(0, m_in - 2)(rng)) % m_in;
    qp.A_in.row(i0).setZero();
    qp.A_in(i0, 0) = 1;
    qp.b_in(i0) = 1;
    qp.A_in.row(i1).setZero();
    qp.A_in(i1, 0) = -1;
    qp.b_in(i1) = 0;
    SCOPED_TRACE(testing::Message() << "trial " << trial << ": n " << n << ", rows " << i0
                                    << " and " << i1 << " of " << m_in);
    const QpResult r = solveDenseQp(qp);
    EXPECT_EQ(r.status, QpStatus::kInfeasible) << r.message;
    EXPECT_FALSE(r.message.empty());
    const IpoptResult ip = solveWithIpoptTight(qp);
    EXPECT_TRUE(ip.infeasible || !ip.success) << ip.status;
  }
}

TEST(DenseQp, InconsistentEqualitiesAreInfeasible) {
  DenseQp qp;
  qp.H = MatX::Identity(3, 3);
  qp.g = VecX::Ones(3);
  qp.A_eq = (MatX(3, 3) << 1, 1, 0, 0, 1, 1, 1, 2, 1).finished();  // row 2 = row 0 + row 1
  qp.b_eq = Eigen::Vector3d(1, 1, 3);                              // but 1 + 1 != 3
  const QpResult r = solveDenseQp(qp);
  EXPECT_EQ(r.status, QpStatus::kInfeasible);
  EXPECT_NE(r.message.find("equality row 2"), std::string::npos) << r.message;
  const IpoptResult ip = solveWithIpoptTight(qp);
  EXPECT_TRUE(ip.infeasible || !ip.success) << ip.status;
}

// ---- bad input ----

void expectBadInput(const DenseQp& qp, const std::string& word) {
  try {
    solveDenseQp(qp);
    ADD_FAILURE() << "no error for " << word;
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
  }
}

DenseQp smallQp() {
  DenseQp qp;
  qp.H = MatX::Identity(3, 3);
  qp.g = VecX::Zero(3);
  qp.A_eq = MatX::Ones(1, 3);
  qp.b_eq = VecX::Ones(1);
  qp.A_in = MatX::Identity(3, 3);
  qp.b_in = VecX::Zero(3);
  return qp;
}

TEST(DenseQp, BadSizesNameTheMatrix) {
  EXPECT_EQ(solveDenseQp(smallQp()).status, QpStatus::kOptimal);
  DenseQp qp = smallQp();
  qp.H = MatX::Identity(3, 2);
  expectBadInput(qp, "H is 3 x 2");
  qp = smallQp();
  qp.g = VecX::Zero(4);
  expectBadInput(qp, "g has 4");
  qp = smallQp();
  qp.A_eq = MatX::Ones(1, 2);
  expectBadInput(qp, "A_eq is 1 x 2");
  qp = smallQp();
  qp.b_eq = VecX::Ones(2);
  expectBadInput(qp, "b_eq has 2");
  qp = smallQp();
  qp.A_in = MatX::Ones(2, 4);
  expectBadInput(qp, "A_in is 2 x 4");
  qp = smallQp();
  qp.b_in = VecX::Ones(1);
  expectBadInput(qp, "b_in has 1");
  qp = smallQp();
  qp.H.resize(0, 0);
  qp.g.resize(0);
  expectBadInput(qp, "H is 0 x 0");
}

TEST(DenseQp, NonFiniteDataNamesTheMatrixAndEntry) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  DenseQp qp = smallQp();
  qp.H(1, 2) = nan;
  expectBadInput(qp, "H(1, 2)");
  qp = smallQp();
  qp.g(0) = std::numeric_limits<double>::infinity();
  expectBadInput(qp, "g(0, 0)");
  qp = smallQp();
  qp.A_eq(0, 1) = nan;
  expectBadInput(qp, "A_eq(0, 1)");
  qp = smallQp();
  qp.b_eq(0) = nan;
  expectBadInput(qp, "b_eq(0, 0)");
  qp = smallQp();
  qp.A_in(2, 0) = nan;
  expectBadInput(qp, "A_in(2, 0)");
  qp = smallQp();
  qp.b_in(1) = nan;
  expectBadInput(qp, "b_in(1, 0)");
}

TEST(DenseQp, IndefiniteOrSingularHIsNumerical) {
  DenseQp qp = smallQp();
  qp.H(2, 2) = -1;
  QpResult r = solveDenseQp(qp);
  EXPECT_EQ(r.status, QpStatus::kNumerical);
  EXPECT_NE(r.message.find("positive definite"), std::string::npos) << r.message;
  qp.H(2, 2) = 0;  // positive semi-definite only
  r = solveDenseQp(qp);
  EXPECT_EQ(r.status, QpStatus::kNumerical) << r.message;
  EXPECT_FALSE(r.message.empty());
}

}  // namespace
}  // namespace skinbot::motion
