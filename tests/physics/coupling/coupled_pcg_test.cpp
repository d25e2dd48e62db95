// Stale-factor PCG (CoupledSolverOptions::stale_factor_pcg_iterations, coupled_pcg.cpp) against
// the reference path (a fresh factorization at every Newton iterate): on the walking beetle
// (feet lifting off and touching down: contact rounds release and hold dofs) and on the
// two-link leg landing with an imposed knee (held skeleton dofs). The bound is issue 12's:
// 1e-4 m of root and skin, 1e-3 rad of joint angle, over the whole run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "physics/coupling/beetle_walk_fixture.h"
#include "physics/coupling/coupled_step.h"
#include "physics/coupling/leg_fixture.h"

namespace {
using namespace skinbot;
namespace cp = skinbot::physics::coupling;

cp::CoupledSolverOptions pcgWith(int iterations) {
  cp::CoupledSolverOptions o;
  o.stale_factor_pcg_iterations = iterations;
  return o;
}

void expectWithinBound(const test::WalkDifference& diff, const char* what) {
  EXPECT_LT(diff.root_m, 1e-4) << what;
  EXPECT_LT(diff.skin_m, 1e-4) << what;
  EXPECT_LT(diff.joint_rad, 1e-3) << what;
}

TEST(CoupledPcg, MatchesTheReferenceOnTheWalkingBeetleWithFewerFactorizations) {
  const test::BeetleWalk b = test::makeBeetleWalk(500);
  const int steps = 16;  // 0.08 s: the swing pair lifts off, the stance pair takes the weight
  test::WalkCounts n_ref, n_pcg, n_giving_up;
  const auto ref = test::walkFor(b, steps, cp::CoupledSolverOptions::reference(), &n_ref);
  const cp::CoupledSolverOptions defaults;
  ASSERT_GT(defaults.stale_factor_pcg_iterations, 0) << "PCG is the default path";
  const auto pcg = test::walkFor(b, steps, defaults, &n_pcg);
  // At most 2 CG iterations: CG gives up on most directions and the step refactors.
  const auto giving_up = test::walkFor(b, steps, pcgWith(2), &n_giving_up);
  const test::WalkDifference d_pcg = test::compareWalks(ref, pcg);
  const test::WalkDifference d_up = test::compareWalks(ref, giving_up);
  std::printf(
      "PCG vs reference: root %.3g m, joints %.3g rad, skin %.3g m; factorizations %d "
      "(reference %d), Newton %d (%d), CG iterations %d, PCG directions %d, "
      "abandoned %d\n",
      d_pcg.root_m, d_pcg.joint_rad, d_pcg.skin_m, n_pcg.factorizations, n_ref.factorizations,
      n_pcg.newton_iterations, n_ref.newton_iterations, n_pcg.cg_iterations, n_pcg.pcg_directions,
      n_pcg.pcg_abandoned);
  std::printf(
      "PCG of 2 iterations: root %.3g m, joints %.3g rad, skin %.3g m; factorizations "
      "%d, abandoned %d\n",
      d_up.root_m, d_up.joint_rad, d_up.skin_m, n_giving_up.factorizations,
      n_giving_up.pcg_abandoned);
  expectWithinBound(d_pcg, "PCG");
  expectWithinBound(d_up, "PCG giving up");
  // PCG did the directions, on far fewer factorizations, without more Newton iterations than
  // an inexact solve can explain (same tolerance in force units).
  EXPECT_GT(n_pcg.pcg_directions, n_pcg.factorizations);
  EXPECT_GE(n_pcg.cg_iterations, n_pcg.pcg_directions);
  EXPECT_LT(3 * n_pcg.factorizations, n_ref.factorizations);
  EXPECT_LE(n_pcg.newton_iterations, n_ref.newton_iterations + n_ref.newton_iterations / 5);
  EXPECT_LE(n_pcg.unconverged_steps, n_ref.unconverged_steps);
  // Giving up refactors: the fallback path ran, and cost factorizations.
  EXPECT_GT(n_giving_up.pcg_abandoned, 0);
  EXPECT_GT(n_giving_up.factorizations, n_pcg.factorizations);
  // Determinism: PCG run again gives the same states bit for bit.
  const auto again = test::walkFor(b, 4, defaults);
  for (size_t i = 0; i < again.size(); ++i) {
    EXPECT_EQ(again[i].skin, pcg[i].skin) << "step " << i;
    EXPECT_EQ(again[i].joints, pcg[i].joints) << "step " << i;
  }
}

/// Skin and knee angle of the leg dropped onto the ground with an imposed knee motion.
std::vector<VecX> legLanding(const cp::CoupledSolverOptions& so, int* pcg_directions) {
  test::Fixture f = test::legFixture(true, true, true, 2e5, 0.045);
  f.model.contact.friction_mu = 0.3;
  f.model.skin.rayleigh_alpha_per_s = 2.0;
  f.model.skeleton.links[1].torque_limit_nm = 50.0;
  cp::Actuation act;
  act.drive = {cp::JointDrive::kImposed};
  act.target_rad = VecX::Zero(1);
  cp::CoupledData d(f.model, f.q0);
  d.v[0] = 0.4;  // moving sideways when it lands: some contacts slide
  physics::fem::NewtonOptions newton;
  newton.max_iterations = 8;
  std::vector<VecX> out;
  for (int s = 0; s < 30; ++s) {
    act.target_rad[0] = 0.3 * std::sin(20.0 * (s + 1) * f.model.timestep_s);
    const cp::CoupledStepReport r = cp::coupledStep(f.model, d, act, newton, so);
    if (pcg_directions) *pcg_directions += r.pcg_directions;
    VecX sample(d.fem.x.size() + d.q.size());
    sample << d.fem.x, d.q;
    out.push_back(sample);
  }
  return out;
}

TEST(CoupledPcg, HoldsImposedJointsAndMatchesTheReferenceOnALandingLeg) {
  int pcg_directions = 0;
  const auto ref = legLanding(cp::CoupledSolverOptions::reference(), nullptr);
  const auto pcg = legLanding(cp::CoupledSolverOptions{}, &pcg_directions);
  double diff = 0;
  for (size_t s = 0; s < ref.size(); ++s)
    diff = std::max(diff, (ref[s] - pcg[s]).cwiseAbs().maxCoeff());
  std::printf(
      "landing leg, PCG vs reference: largest skin or q difference %.3g; PCG "
      "directions %d\n",
      diff, pcg_directions);
  EXPECT_GT(pcg_directions, 0);
  EXPECT_LT(diff, 1e-4);
}

}  // namespace
