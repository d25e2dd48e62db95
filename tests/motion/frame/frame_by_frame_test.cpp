// The frame-by-frame pass (motion/frame/frame_by_frame) on the beetle at a coarse skin, built
// the way the motion stage builds it (design::designRobot, design::toCoupledModel, the sole
// patches as contact groups): standing, following its rest pose.
#include "motion/frame/frame_by_frame.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "motion/frame/beetle_fixture.h"

namespace {

using namespace skinbot;
using test::Beetle;
using test::standingPlan;

const Beetle& beetle() {
  static const Beetle b = test::buildBeetle(1200);
  return b;
}

TEST(FrameByFrame, BeetleStandsTenFramesWithinTheMotorLimitsAndTheSupportPolygon) {
  const Beetle& b = beetle();
  ASSERT_EQ(b.groups.size(), 20u) << "5 sole patches per foot";
  const int frames = 11;  // 10 steps
  const motion::GaitPlan plan = standingPlan(b.design, frames, b.model.timestep_s);
  ASSERT_EQ(plan.feet.size(), 4u);
  const std::vector<VecX> qbar(static_cast<size_t>(frames), b.q0);
  const auto res = motion::runFrameByFrame(b.model, b.q0, b.design.skinning, b.groups, plan, qbar);
  ASSERT_TRUE(res.failure.empty()) << res.failure;
  ASSERT_EQ(static_cast<int>(res.frames.size()), frames - 1);
  const int nj = b.model.skeleton.numJoints();
  int converged = 0;
  const double weight_n = (b.model.skeleton.totalMass() + b.model.skin.total_mass_kg) * 9.81;
  for (const auto& fr : res.frames) {
    SCOPED_TRACE("frame " + std::to_string(fr.frame));
    ASSERT_TRUE(fr.q.allFinite());
    ASSERT_TRUE(fr.tau_nm.allFinite());
    for (int j = 0; j < nj; ++j) {
      const double U = b.model.skeleton.links[static_cast<size_t>(j + 1)].torque_limit_nm;
      if (U > 0) EXPECT_LE(std::abs(fr.tau_nm[j]), U * (1 + 1e-9)) << "joint " << j;
    }
    EXPECT_TRUE(fr.has_cop);
    EXPECT_GT(fr.cop_margin_m, 0.0) << "QP COP inside the scheduled polygon";
    EXPECT_LT(fr.slack_total, 1e-9);
    EXPECT_TRUE(fr.step_has_cop);
    EXPECT_GT(fr.step_cop_margin_m, 0.0) << "the step's COP inside too";
    // The QP's patch forces against the step's (per-vertex exact Coulomb cone, full Newton
    // solve): within 1 N per patch (patch forces are 1-3 N) and 5 % of the weight in total.
    EXPECT_LT(fr.force_diff_max_n, 1.0);
    EXPECT_LT(fr.total_force_diff_n, 0.05 * weight_n);
    // Standing: the root stays within 5 mm of the rest pose, the joints within 1 degree.
    EXPECT_LT((fr.q.head<3>() - b.q0.head<3>()).norm(), 0.005);
    EXPECT_LT((fr.q.tail(nj) - b.q0.tail(nj)).cwiseAbs().maxCoeff(), 1.0 * M_PI / 180);
    converged += fr.converged;
    if (!fr.converged)
      for (const auto& r : fr.round_log) {
        std::string l;
        for (auto x : r.labels) l.push_back(motion::patchLabelLetter(x));
        std::printf("  round %s %s obj %.6g\n", l.c_str(), motion::qpStatusName(r.status),
                    r.objective);
      }
    std::printf(
        "frame %d: labels %s rounds %d  QP Fn %.3f N  step Fn %.3f N  |dF|max %.3f N  "
        "|dF|sum %.3f N  COP margin %.4f / step %.4f m  tau max %.3f N·m  cond %.2f ms "
        "(asm %.2f fac %.2f sol %.2f)  QP %.2f ms  step %.1f ms\n",
        fr.frame, fr.labels.c_str(), fr.rounds, fr.qp_normal_force_n, fr.step_normal_force_n,
        fr.force_diff_max_n, fr.total_force_diff_n, fr.cop_margin_m, fr.step_cop_margin_m,
        fr.tau_nm.cwiseAbs().maxCoeff(), 1e3 * fr.condense_s, 1e3 * fr.assembly_s,
        1e3 * fr.factorization_s, 1e3 * fr.solve_s, 1e3 * fr.qp_s, 1e3 * fr.step_s);
    EXPECT_EQ(fr.step_saturated, 0) << "the QP's torques are within the limits";
    std::printf("  step: %d stick, %d slide vertices\n", fr.step_stick, fr.step_slide);
    std::printf("  root moved %.3f mm, joints max %.4f deg from rest\n",
                1e3 * (fr.q.head<3>() - b.q0.head<3>()).norm(),
                (fr.q.tail(nj) - b.q0.tail(nj)).cwiseAbs().maxCoeff() * 180 / M_PI);
  }
  // Labels that cycle (a patch toggling static / sliding) end a frame unconverged.
  EXPECT_GE(converged, 8) << "frames whose labels repeated";
  std::printf(
      "median per frame %.2f ms: condensation %.2f (assembly %.2f, factorization %.2f, "
      "solve %.2f), QP %.2f; step %.1f ms\n",
      1e3 * res.median_frame_s, 1e3 * res.median_condense_s, 1e3 * res.median_assembly_s,
      1e3 * res.median_factorization_s, 1e3 * res.median_solve_s, 1e3 * res.median_qp_s,
      1e3 * res.median_step_s);
}

TEST(FrameByFrame, MotorLimitsBelowTheStandingTorquesAreHeldOnEveryFrame) {
  const Beetle& b = beetle();
  physics::coupling::CoupledModel weak = b.model;
  constexpr double kLimit = 0.25;  // N·m; standing needs about 0.43 at the knees
  for (size_t l = 1; l < weak.skeleton.links.size(); ++l)
    weak.skeleton.links[l].torque_limit_nm = kLimit;
  const int frames = 4;
  const motion::GaitPlan plan = standingPlan(b.design, frames, weak.timestep_s);
  const std::vector<VecX> qbar(static_cast<size_t>(frames), b.q0);
  const auto res = motion::runFrameByFrame(weak, b.q0, b.design.skinning, b.groups, plan, qbar);
  ASSERT_TRUE(res.failure.empty()) << res.failure;
  ASSERT_EQ(static_cast<int>(res.frames.size()), frames - 1);
  int at_limit = 0;
  for (const auto& fr : res.frames) {
    EXPECT_LE(fr.tau_nm.cwiseAbs().maxCoeff(), kLimit * (1 + 1e-9)) << "frame " << fr.frame;
    at_limit += fr.tau_nm.cwiseAbs().maxCoeff() > kLimit * (1 - 1e-6);
  }
  EXPECT_GE(at_limit, 1) << "the limit was meant to be active";
  EXPECT_LE(res.torque_max_nm.maxCoeff(), kLimit * (1 + 1e-9));
}

TEST(FrameByFrame, TheFollowTermPullsTowardsThePlansNextFrame) {
  // The same first frame with the plan's next root 2 mm higher or lower (joints at rest, so the
  // target is not reachable with the feet held: only its sign is checked; measured: the root
  // ends 0.0008 mm higher with the higher target, the joints' follow rows resist the rest).
  const Beetle& b = beetle();
  const motion::GaitPlan plan = standingPlan(b.design, 2, b.model.timestep_s);
  double z[2];
  for (int s = 0; s < 2; ++s) {
    std::vector<VecX> qbar(2, b.q0);
    qbar[1][2] += (s == 0 ? 1 : -1) * 0.002;
    const auto res =
        motion::runFrameByFrame(b.model, b.q0, b.design.skinning, b.groups, plan, qbar);
    ASSERT_TRUE(res.failure.empty()) << res.failure;
    ASSERT_EQ(res.frames.size(), 1u);
    z[s] = res.frames[0].q[2];
  }
  std::printf("root z after one frame: %.6f mm (plan +2 mm), %.6f mm (plan -2 mm)\n",
              1e3 * (z[0] - b.q0[2]), 1e3 * (z[1] - b.q0[2]));
  EXPECT_GT(z[0], z[1]);
}

TEST(FrameByFrame, AFailingQpEndsThePassSayingWhichFrameAndWhy) {
  const Beetle& b = beetle();
  const motion::GaitPlan plan = standingPlan(b.design, 4, b.model.timestep_s);
  const std::vector<VecX> qbar(4, b.q0);
  motion::FrameByFrameOptions o;
  o.qpcc.qp.max_iterations = 3;  // far fewer than the 60 equality rows of round 0
  const auto res =
      motion::runFrameByFrame(b.model, b.q0, b.design.skinning, b.groups, plan, qbar, o);
  EXPECT_TRUE(res.frames.empty());
  EXPECT_EQ(res.failed_frame, 0);
  EXPECT_EQ(res.failed_status, motion::QpStatus::kIterationLimit);
  EXPECT_EQ(res.failure.rfind("frame 0: QPCC round 0", 0), 0u) << res.failure;
  EXPECT_NE(res.failure.find("iteration limit"), std::string::npos) << res.failure;
}

TEST(FrameByFrame, ANonFinitePlanFrameStopsThePassNamingFrameStageAndQuantity) {
  const Beetle& b = beetle();
  const motion::GaitPlan plan = standingPlan(b.design, 4, b.model.timestep_s);
  std::vector<VecX> qbar(4, b.q0);
  qbar[2][7] = std::nan("");  // the first joint's angle in the plan's frame 2
  const auto res = motion::runFrameByFrame(b.model, b.q0, b.design.skinning, b.groups, plan, qbar);
  EXPECT_EQ(res.failed_frame, 1);
  ASSERT_EQ(res.frames.size(), 1u) << "the frame before the NaN is kept";
  EXPECT_TRUE(res.frames[0].q.allFinite());
  EXPECT_EQ(res.failure.rfind("frame 1, stage targets: the plan's joint positions for frame 2", 0),
            0u)
      << res.failure;
}

TEST(FrameByFrame, InconsistentInputsAreRejected) {
  const Beetle& b = beetle();
  const motion::GaitPlan plan = standingPlan(b.design, 3, b.model.timestep_s);
  EXPECT_THROW((void)motion::runFrameByFrame(b.model, b.q0, b.design.skinning, b.groups, plan,
                                             std::vector<VecX>(2, b.q0)),
               Error);
  motion::GaitPlan other = plan;
  other.timestep_s *= 2;
  EXPECT_THROW((void)motion::runFrameByFrame(b.model, b.q0, b.design.skinning, b.groups, other,
                                             std::vector<VecX>(3, b.q0)),
               Error);
}

}  // namespace
