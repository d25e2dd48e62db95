// The coupled step's chord steps (CoupledSolverOptions::max_factor_reuse, the fast path before
// stale-factor PCG, which coupled_pcg_test.cpp checks) against the reference path
// (CoupledSolverOptions::reference(): the solver before issue 12) on the walking beetle: a
// servo-driven trot with feet lifting off and touching down, at a small skin and the motion checks'
// Newton budget (8 iterations). And the line search's slope (stages::meritSlope) against
// central differences of the merit on the skinned leg.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "physics/coupling/beetle_walk_fixture.h"
#include "physics/coupling/coupled_stages.h"
#include "physics/coupling/coupled_step.h"
#include "physics/coupling/leg_fixture.h"

namespace {
using namespace skinbot;
namespace cp = skinbot::physics::coupling;

/// test::walkFor with the counts this file reads.
std::vector<test::WalkSample> walkCounting(const test::BeetleWalk& b, int steps,
                                           const cp::CoupledSolverOptions& so, int* factorizations,
                                           int* newton_iterations = nullptr,
                                           int* unconverged_steps = nullptr) {
  test::WalkCounts n;
  std::vector<test::WalkSample> out = test::walkFor(b, steps, so, &n);
  if (factorizations) *factorizations += n.factorizations;
  if (newton_iterations) *newton_iterations += n.newton_iterations;
  if (unconverged_steps) *unconverged_steps += n.unconverged_steps;
  return out;
}

/// The defaults with chord steps instead of stale-factor PCG.
cp::CoupledSolverOptions chordSteps() {
  cp::CoupledSolverOptions o;
  o.stale_factor_pcg_iterations = 0;
  return o;
}

TEST(CoupledNewton, ChordStepsMatchTheReferenceOnTheWalkingBeetle) {
  const test::BeetleWalk b = test::makeBeetleWalk(500);
  const int steps = 16;  // 0.08 s: the swing pair lifts off, the stance pair takes the weight
  int f_ref = 0, f_fast = 0;
  const auto ref = walkCounting(b, steps, cp::CoupledSolverOptions::reference(), &f_ref);
  const auto fast = walkCounting(b, steps, chordSteps(), &f_fast);
  const test::WalkDifference diff = test::compareWalks(ref, fast);
  std::printf(
      "chord steps vs reference: root %.3g m, joints %.3g rad, skin %.3g m; factorizations %d "
      "(reference %d)\n",
      diff.root_m, diff.joint_rad, diff.skin_m, f_fast, f_ref);
  EXPECT_LT(diff.root_m, 1e-4);
  EXPECT_LT(diff.skin_m, 1e-4);
  EXPECT_LT(diff.joint_rad, 1e-3);
  // The robot did move: the comparison is not of two standing-still runs.
  double moved = 0;
  for (int v = 0; v < ref.back().skin.size() / 3; ++v)
    moved = std::max(
        moved,
        (ref.back().skin.segment<3>(3 * v) - b.design.shell.tets.V.row(v).transpose()).norm());
  EXPECT_GT(moved, 1e-3);
  EXPECT_LE(f_fast, f_ref);
  // Determinism: the chord path run again gives the same states bit for bit.
  const auto again = walkCounting(b, 4, chordSteps(), nullptr);
  for (size_t i = 0; i < again.size(); ++i) {
    EXPECT_EQ(again[i].skin, fast[i].skin) << "step " << i;
    EXPECT_EQ(again[i].joints, fast[i].joints) << "step " << i;
  }
}

// Inexact contact rounds (off by default: another consistent active set, see coupled_data.h)
// end their steps on a converged solve whose labels it confirms as often as the fast path
// does, with fewer Newton iterations, and stay near it on this short walk.
TEST(CoupledNewton, InexactContactRoundsEndOnAConvergedConsistentSolve) {
  const test::BeetleWalk b = test::makeBeetleWalk(500);
  const int steps = 16;
  int f_fast = 0, f_inexact = 0, it_fast = 0, it_inexact = 0, bad_fast = 0, bad_inexact = 0;
  cp::CoupledSolverOptions inexact;
  inexact.inexact_round_iterations = 2;
  const auto fast =
      walkCounting(b, steps, cp::CoupledSolverOptions{}, &f_fast, &it_fast, &bad_fast);
  const auto loose = walkCounting(b, steps, inexact, &f_inexact, &it_inexact, &bad_inexact);
  const test::WalkDifference diff = test::compareWalks(fast, loose);
  std::printf(
      "inexact vs fast: root %.3g m, joints %.3g rad, skin %.3g m; Newton %d (%d), "
      "factorizations %d (%d); steps not converged %d (%d)\n",
      diff.root_m, diff.joint_rad, diff.skin_m, it_inexact, it_fast, f_inexact, f_fast, bad_inexact,
      bad_fast);
  EXPECT_LT(it_inexact, it_fast);
  EXPECT_LE(bad_inexact, bad_fast);
  EXPECT_LT(diff.root_m, 2e-3);
  EXPECT_LT(diff.joint_rad, 0.05);
}

}  // namespace

TEST(CoupledNewton, MeritSlopeIsTheDirectionalDerivativeOfTheMerit) {
  // The Armijo test of the line search compares Phi's decrease with its slope along the Newton
  // direction. On the skinned leg (fixed root, gravity, no contact) at an iterate away from the
  // minimum, along a random direction that keeps the glue dofs on the links (dy = 0 there; the
  // glue follows w), the slope must equal central differences of Phi. g_w already holds the
  // skin's pull through the glue: adding g_G . Jg dw once more (the slope before this test)
  // is off by a term that is checked to be far above the tolerance here.
  test::Fixture f = test::legFixture(false, true, false, 2e5);
  cp::CoupledData d(f.model, f.q0);
  const cp::stages::StepContext c = cp::stages::makeContext(f.model, d);
  cp::CoupledStepReport rep;
  cp::stages::saveStartState(d);
  cp::stages::predict(c, cp::Actuation{}, rep);
  std::mt19937 rng(11);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int i = 0; i < c.nv; ++i) d.w[i] += 0.05 * n01(rng);
  for (int i = 0; i < c.nx; ++i)
    if (!d.constrained_dof[static_cast<size_t>(i)]) d.y[i] += 5e-4 * n01(rng);
  cp::stages::assembleNewtonSystem(c, d.ws.q_start, d.ws.joints, d.w, d.y);
  for (int i = 0; i < c.nv; ++i) d.dw[i] = 0.1 * n01(rng);
  for (int i = 0; i < c.nx; ++i)
    d.dy[i] = d.constrained_dof[static_cast<size_t>(i)] ? 0.0 : 1e-3 * n01(rng);
  const double slope = cp::stages::meritSlope(c);
  const double glue_term = d.ws.gG.dot(d.Jg * d.dw);
  const VecX w0 = d.w, y0 = d.y, dw = d.dw, dy = d.dy;
  auto phiAt = [&](double t) {
    VecX w = w0 + t * dw, y = y0 + t * dy;
    return cp::stages::meritValue(c, d.ws.joints, w, y, rep);
  };
  const double h = 1e-5;
  const double fd = (phiAt(h) - phiAt(-h)) / (2 * h);
  const double tol = 1e-5 * (std::abs(fd) + std::abs(glue_term));
  std::printf("merit slope %.9g, central difference %.9g, glue term %.3g\n", slope, fd,
              glue_term);
  EXPECT_NEAR(slope, fd, tol);
  EXPECT_GT(std::abs(glue_term), 100 * tol) << "the case would not tell a double-counted glue pull";
}

