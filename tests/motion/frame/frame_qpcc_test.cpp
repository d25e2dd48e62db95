// One frame's QPCC (motion/frame/frame_qpcc) on hand-built condensations of point masses,
// x+ = x + dt v + dt^2 / m (f + m g + f_ext), where every label and force is known in closed
// form: static and sliding blocks on a tilted ground, a block pulled off the ground, the motor
// limit and the elastic COP constraint.
#include "motion/frame/frame_qpcc.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace {

using namespace skinbot;
using motion::PatchLabel;
namespace cp = physics::coupling;

constexpr double kDt = 0.01, kMass = 0.5, kG = 9.81;

/// Point masses at rest at `x` (one single-vertex patch each), gravity g, external forces, and
/// torque columns: X_tau.col(j) of mass k is dt^2 / m tau_dir[k][j] (no skeleton: nv = 0).
cp::CondensedFrame pointMasses(const std::vector<Vec3>& x, const Vec3& g,
                               const std::vector<Vec3>& f_ext, const MatX& tau_dirs) {
  const int np = static_cast<int>(x.size()), nj = static_cast<int>(tau_dirs.cols());
  cp::CondensedFrame cf;
  cf.dq0 = VecX::Zero(0);
  cf.DQ_tau = MatX::Zero(0, nj);
  cf.DQ_f = MatX::Zero(0, 3 * np);
  cf.x0 = VecX::Zero(3 * np);
  cf.X_f = MatX::Zero(3 * np, 3 * np);
  cf.X_tau = MatX::Zero(3 * np, nj);
  const double s = kDt * kDt / kMass;
  for (int k = 0; k < np; ++k) {
    cf.x0.segment<3>(3 * k) =
        x[static_cast<size_t>(k)] + kDt * kDt * g + s * f_ext[static_cast<size_t>(k)];
    cf.X_f.block<3, 3>(3 * k, 3 * k) = s * Mat3::Identity();
    if (nj > 0) cf.X_tau.middleRows(3 * k, 3) = s * tau_dirs.middleRows(3 * k, 3);
  }
  return cf;
}

motion::FrameQpccInput inputFor(const std::vector<Vec3>& x, int nj, double mu) {
  motion::FrameQpccInput in;
  for (size_t k = 0; k < x.size(); ++k) {
    motion::QpccPatch p;
    p.rows = {static_cast<int>(k)};
    p.stance = true;
    p.p_start = x[k];
    p.ground_height_m = x[k].z();
    in.patches.push_back(p);
  }
  in.dq_prev = in.dq_target = VecX::Zero(0);
  in.tau_prev = in.torque_limit_nm = VecX::Zero(nj);
  in.friction_mu = mu;
  in.timestep_s = kDt;
  return in;
}

Vec3 tiltedGravity(double theta) { return kG * Vec3(std::sin(theta), 0, -std::cos(theta)); }

std::vector<Vec2> box(double x0, double x1, double y0, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

TEST(FrameQpcc, BlockJustBelowTheFrictionLimitIsStaticWithTheHoldingForce) {
  const double mu = 0.5, theta = std::atan(0.95 * mu);
  const std::vector<Vec3> x = {Vec3(0.1, 0.2, 0)};
  const Vec3 g = tiltedGravity(theta);
  const auto cf = pointMasses(x, g, {Vec3::Zero()}, MatX::Zero(3, 0));
  const auto r = motion::solveFrameQpcc(cf, inputFor(x, 0, mu));
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_TRUE(r.converged);
  ASSERT_EQ(r.labels.size(), 1u);
  EXPECT_EQ(r.labels[0], PatchLabel::kStatic);
  EXPECT_EQ(r.rounds.size(), 1u);
  EXPECT_LT((r.patch_force[0] - (-kMass * g)).norm(), 1e-8 * kMass * kG);
  EXPECT_LT((r.patch_end[0] - x[0]).norm(), 1e-12);
  // The force as non-negative pyramid coefficients inside the pyramid.
  EXPECT_GE(r.c.minCoeff(), 0.0);
  EXPECT_LT(r.c.head<4>().sum(), mu * r.c[4]);
}

TEST(FrameQpcc, BlockJustAboveTheFrictionLimitSlidesOnTheCone) {
  const double mu = 0.5, theta = std::atan(1.05 * mu);
  const std::vector<Vec3> x = {Vec3(0, 0, 0)};
  const Vec3 g = tiltedGravity(theta);
  const auto cf = pointMasses(x, g, {Vec3::Zero()}, MatX::Zero(3, 0));
  const auto r = motion::solveFrameQpcc(cf, inputFor(x, 0, mu));
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_TRUE(r.converged);
  ASSERT_EQ(r.rounds.size(), 2u);  // fixed, then sliding (repeated)
  EXPECT_EQ(r.rounds[0].labels[0], PatchLabel::kStatic);
  EXPECT_EQ(r.labels[0], PatchLabel::kSliding);
  EXPECT_LT((r.slip_dir[0] - Vec2(1, 0)).norm(), 1e-12);  // down the slope, +x
  const Vec3 F = r.patch_force[0];
  const double Fn = kMass * kG * std::cos(theta);
  EXPECT_NEAR(F.z(), Fn, 1e-8 * Fn);
  EXPECT_NEAR(F.head<2>().norm(), mu * F.z(), 1e-8 * Fn);
  EXPECT_LT(F.x(), 0.0);  // opposing the slip
  // It slides by dt^2 g (sin - mu cos) and stays on the ground.
  EXPECT_NEAR(r.patch_end[0].x(), kDt * kDt * kG * (std::sin(theta) - mu * std::cos(theta)), 1e-12);
  EXPECT_NEAR(r.patch_end[0].y(), 0.0, 1e-12);
  EXPECT_NEAR(r.patch_end[0].z(), 0.0, 1e-12);
}

TEST(FrameQpcc, DiagonalSlopeUsesThePyramidNotTheCircle) {
  // Down a slope along (1, 1) / sqrt 2 with tan(theta) = 0.9 mu: inside the Coulomb circle but
  // outside the four-direction pyramid (|F_t|_1 = sqrt 2 |F_t|), so the QP lets it slide, with
  // the pyramid's friction along the diagonal: |F_t| = mu F_n / sqrt 2.
  const double mu = 0.5, theta = std::atan(0.9 * mu);
  const std::vector<Vec3> x = {Vec3(0, 0, 0)};
  const Vec3 g = kG * Vec3(std::sin(theta) / std::sqrt(2.0), std::sin(theta) / std::sqrt(2.0),
                           -std::cos(theta));
  const auto cf = pointMasses(x, g, {Vec3::Zero()}, MatX::Zero(3, 0));
  const auto r = motion::solveFrameQpcc(cf, inputFor(x, 0, mu));
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.labels[0], PatchLabel::kSliding);
  EXPECT_LT((r.slip_dir[0] - Vec2(1, 1).normalized()).norm(), 1e-9);
  const Vec3 F = r.patch_force[0];
  EXPECT_NEAR(F.head<2>().norm(), mu * F.z() / std::sqrt(2.0), 1e-8 * F.z());
  EXPECT_NEAR(r.c.head<4>().sum(), mu * r.c[4], 1e-8 * F.z());  // on the pyramid
  EXPECT_GT(r.patch_end[0].x(), 0.0);
  EXPECT_NEAR(r.patch_end[0].x(), r.patch_end[0].y(), 1e-12);
}

TEST(FrameQpcc, BlockPulledUpHarderThanItsWeightBreaksWithZeroForce) {
  const std::vector<Vec3> x = {Vec3(0, 0, 0)};
  const Vec3 g(0, 0, -kG);
  const Vec3 pull(0, 0, 2 * kMass * kG);
  const auto cf = pointMasses(x, g, {pull}, MatX::Zero(3, 0));
  const auto r = motion::solveFrameQpcc(cf, inputFor(x, 0, 0.8));
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.rounds[0].labels[0], PatchLabel::kStatic);
  // Round 0 held it with a pulling force (-m g); the next round releases it.
  EXPECT_EQ(r.labels[0], PatchLabel::kBreaking);
  EXPECT_LT(r.patch_force[0].norm(), 1e-9);
  EXPECT_NEAR(r.patch_end[0].z(), kDt * kDt * kG, 1e-12);  // (2 m g - m g) dt^2 / m
  EXPECT_FALSE(r.has_cop);
}

/// Two masses on the ground at x = 0 and x = 1; one torque pushes the first down and the second
/// up, so the normal forces are m g + tau and m g - tau and the COP is at (m g - tau) / (2 m g).
struct TwoMasses {
  std::vector<Vec3> x = {Vec3(0, 0, 0), Vec3(1, 0, 0)};
  cp::CondensedFrame cf;
  motion::FrameQpccInput in;
  TwoMasses(double limit, double tau_prev) {
    MatX dirs = MatX::Zero(6, 1);
    dirs(2, 0) = -1;
    dirs(5, 0) = 1;
    cf = pointMasses(x, Vec3(0, 0, -kG), {Vec3::Zero(), Vec3::Zero()}, dirs);
    in = inputFor(x, 1, 0.8);
    in.torque_limit_nm[0] = limit;
    in.tau_prev[0] = tau_prev;
  }
};

TEST(FrameQpcc, TorqueLimitIsHard) {
  const double mg = kMass * kG;
  TwoMasses t(0.3 * mg, 0.8 * mg);  // wants 0.8 m g, may use 0.3 m g
  const auto r = motion::solveFrameQpcc(t.cf, t.in);
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_LE(std::abs(r.tau[0]), 0.3 * mg * (1 + 1e-12));
  EXPECT_NEAR(r.tau[0], 0.3 * mg, 1e-9);
  EXPECT_NEAR(r.patch_force[0].z(), 1.3 * mg, 1e-8);
  EXPECT_NEAR(r.patch_force[1].z(), 0.7 * mg, 1e-8);
}

TEST(FrameQpcc, CopConstraintActiveWithZeroSlackWhenFeasible) {
  const double mg = kMass * kG;
  TwoMasses t(10 * mg, 0.8 * mg);  // unconstrained: COP at x = 0.1
  t.in.support_polygon = box(0.3, 1.2, -1, 1);
  const auto r = motion::solveFrameQpcc(t.cf, t.in);
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_EQ(r.slack.size(), 4);
  EXPECT_LT(r.slack_total, 1e-9);
  ASSERT_TRUE(r.has_cop);
  EXPECT_NEAR(r.cop.x(), 0.3, 1e-8);  // on the edge x = 0.3
  EXPECT_NEAR(r.cop_margin_m, 0.0, 1e-8);
  EXPECT_NEAR(r.tau[0], 0.4 * mg, 1e-7);
  // The reported objective (terms + slack + Tikhonov) is the last QP's with its constant.
  EXPECT_NEAR(r.objective, r.rounds.back().objective, 1e-9 * std::max(1.0, r.objective));
  // ... and differs from the weighted terms by the Tikhonov part only (1e-6 relative).
  EXPECT_NEAR(r.objective, r.term_torque + r.term_slack, 2e-6 * std::max(1.0, r.objective));
  // Without the polygon the torque follows tau_prev and the COP goes to 0.1.
  t.in.support_polygon.clear();
  const auto free = motion::solveFrameQpcc(t.cf, t.in);
  ASSERT_TRUE(free.ok);
  EXPECT_NEAR(free.cop.x(), 0.1, 1e-6);
}

TEST(FrameQpcc, InfeasibleCopReturnsTheSmallestViolationAsSlack) {
  const double mg = kMass * kG;
  TwoMasses t(0.5 * mg, 0.8 * mg);
  // The COP can reach at most x = 0.75 (tau = -0.5 m g); the polygon starts at x = 0.9. The
  // smallest violation of the edge x >= 0.9 is sum F_n (0.9 - x_k) = 0.8 m g + tau = 0.3 m g.
  t.in.support_polygon = box(0.9, 2.0, -1, 1);
  const auto r = motion::solveFrameQpcc(t.cf, t.in);
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_NEAR(r.tau[0], -0.5 * mg, 1e-8);
  EXPECT_NEAR(r.slack_total, 0.3 * mg, 1e-7);
  EXPECT_NEAR(r.slack[3], 0.3 * mg, 1e-7);  // edge 3: (0.9, 1) -> (0.9, -1), x >= 0.9
  EXPECT_NEAR(r.cop.x(), 0.75, 1e-8);
  EXPECT_NEAR(r.cop_margin_m, -0.15, 1e-8);
}

TEST(FrameQpcc, UnscheduledPatchCarriesNoForce) {
  const double mg = kMass * kG;
  TwoMasses t(10 * mg, 0.0);
  t.in.patches[1].stance = false;
  const auto r = motion::solveFrameQpcc(t.cf, t.in);
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_EQ(r.labels[1], PatchLabel::kFree);
  EXPECT_LT(r.patch_force[1].norm(), 1e-12);
  // The first mass carries its weight plus the torque that keeps the free one from falling
  // (the follow terms are absent, so only the torque smoothness acts: tau = 0).
  EXPECT_NEAR(r.patch_force[0].z(), mg + r.tau[0], 1e-8);
}

TEST(FrameQpcc, BadInputsNameWhatIsWrong) {
  TwoMasses t(1, 0);
  auto in = t.in;
  in.patches[0].rows = {7};
  try {
    (void)motion::solveFrameQpcc(t.cf, in);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    EXPECT_NE(std::string(e.what()).find("patch 0: row 7"), std::string::npos) << e.what();
  }
  in = t.in;
  in.tau_prev = VecX::Zero(3);
  EXPECT_THROW((void)motion::solveFrameQpcc(t.cf, in), Error);
}

}  // namespace
