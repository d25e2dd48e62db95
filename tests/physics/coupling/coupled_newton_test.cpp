// The coupled step's fast path (CoupledSolverOptions defaults: chord steps on a reused
// factor) against the reference path (CoupledSolverOptions::reference(): the solver
// before issue 12) on the walking beetle: a servo-driven trot with feet lifting off and touching
// down, at a small skin and the motion checks' Newton budget (8 iterations).
#include <gtest/gtest.h>

#include <cstdio>

#include "physics/coupling/beetle_walk_fixture.h"
#include "physics/coupling/coupled_step.h"

namespace {
using namespace skinbot;
namespace cp = skinbot::physics::coupling;

std::vector<test::WalkSample> walkFor(const test::BeetleWalk& b, int steps,
                                      const cp::CoupledSolverOptions& so, int* factorizations,
                                      int* newton_iterations = nullptr,
                                      int* unconverged_steps = nullptr) {
  physics::fem::NewtonOptions newton;
  newton.max_iterations = 8;  // motion/track_plan.cpp's budget
  cp::CoupledData d(b.model, b.q0);
  std::vector<test::WalkSample> out;
  const int nj = b.model.skeleton.numJoints();
  for (int s = 0; s < steps; ++s) {
    const cp::CoupledStepReport r =
        cp::coupledStep(b.model, d, test::walkActuation(b, s), newton, so);
    if (factorizations) *factorizations += r.factorizations;
    if (newton_iterations) *newton_iterations += r.newton_iterations;
    if (unconverged_steps && !(r.newton_converged && r.contact_converged)) ++*unconverged_steps;
    out.push_back({d.q.head<3>(), d.q.tail(nj), d.fem.x});
  }
  return out;
}

TEST(CoupledNewton, FastPathMatchesTheReferenceOnTheWalkingBeetle) {
  const test::BeetleWalk b = test::makeBeetleWalk(500);
  const int steps = 16;  // 0.08 s: the swing pair lifts off, the stance pair takes the weight
  int f_ref = 0, f_fast = 0;
  const auto ref = walkFor(b, steps, cp::CoupledSolverOptions::reference(), &f_ref);
  const auto fast = walkFor(b, steps, cp::CoupledSolverOptions{}, &f_fast);
  const test::WalkDifference diff = test::compareWalks(ref, fast);
  std::printf(
      "fast vs reference: root %.3g m, joints %.3g rad, skin %.3g m; factorizations %d "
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
  // Determinism: the fast path run again gives the same states bit for bit.
  const auto again = walkFor(b, 4, cp::CoupledSolverOptions{}, nullptr);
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
  const auto fast = walkFor(b, steps, cp::CoupledSolverOptions{}, &f_fast, &it_fast, &bad_fast);
  const auto loose = walkFor(b, steps, inexact, &f_inexact, &it_inexact, &bad_inexact);
  const test::WalkDifference diff = test::compareWalks(fast, loose);
  std::printf("inexact vs fast: root %.3g m, joints %.3g rad, skin %.3g m; Newton %d (%d), "
              "factorizations %d (%d); steps not converged %d (%d)\n",
              diff.root_m, diff.joint_rad, diff.skin_m, it_inexact, it_fast, f_inexact, f_fast,
              bad_inexact, bad_fast);
  EXPECT_LT(it_inexact, it_fast);
  EXPECT_LE(bad_inexact, bad_fast);
  EXPECT_LT(diff.root_m, 2e-3);
  EXPECT_LT(diff.joint_rad, 0.05);
}

}  // namespace
