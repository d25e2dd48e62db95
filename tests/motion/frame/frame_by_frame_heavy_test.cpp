// The frame-by-frame pass on a finer beetle skin, for the per-frame time against one sparse
// factorization of the same skin (DESIGN.md "Performance targets": condensation and QP rounds
// within 2x a factorization, the condensation within 1.2x). Reduced by default to a 3,000-vertex
// skin and 5 frames; SKINBOT_FULL=1: the robot's own resolution (about 14k vertices), 20 frames.
// Times are printed, never gated; the standing invariants are checked.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "motion/frame/beetle_fixture.h"
#include "motion/frame/frame_by_frame.h"

namespace {

using namespace skinbot;

TEST(FrameByFrameHeavy, BeetleStandsOnAFinerSkinWithTheTimeBreakdown) {
  const bool full = std::getenv("SKINBOT_FULL") != nullptr;
  const test::Beetle b = test::buildBeetle(full ? 0 : 3000);
  const int frames = full ? 21 : 6;
  const motion::GaitPlan plan = test::standingPlan(b.design, frames, b.model.timestep_s);
  const std::vector<VecX> qbar(static_cast<size_t>(frames), b.q0);
  const auto res = motion::runFrameByFrame(b.model, b.q0, b.design.skinning, b.groups, plan, qbar);
  ASSERT_TRUE(res.failure.empty()) << res.failure;
  ASSERT_EQ(static_cast<int>(res.frames.size()), frames - 1);
  const int nj = b.model.skeleton.numJoints();
  for (const auto& fr : res.frames) {
    SCOPED_TRACE("frame " + std::to_string(fr.frame));
    ASSERT_TRUE(fr.q.allFinite());
    for (int j = 0; j < nj; ++j) {
      const double U = b.model.skeleton.links[static_cast<size_t>(j + 1)].torque_limit_nm;
      if (U > 0) EXPECT_LE(std::abs(fr.tau_nm[j]), U * (1 + 1e-9)) << "joint " << j;
    }
    EXPECT_GT(fr.cop_margin_m, 0.0);
    EXPECT_GT(fr.step_cop_margin_m, 0.0);
    EXPECT_LT((fr.q.head<3>() - b.q0.head<3>()).norm(), 0.005);
  }
  const double fac = res.median_factorization_s;
  std::printf(
      "skin %d vertices, %zu patches, %d frames: median per frame %.1f ms = "
      "condensation %.1f (assembly %.1f, factorization %.1f, solve %.1f) + QP %.1f; "
      "frame / factorization %.2f, condensation / factorization %.2f; step %.1f ms; "
      "max |F_qp - F_step| per patch %.3f N\n",
      b.model.skin.numVertices(), b.groups.size(), frames - 1, 1e3 * res.median_frame_s,
      1e3 * res.median_condense_s, 1e3 * res.median_assembly_s, 1e3 * fac, 1e3 * res.median_solve_s,
      1e3 * res.median_qp_s, fac > 0 ? res.median_frame_s / fac : 0.0,
      fac > 0 ? res.median_condense_s / fac : 0.0, 1e3 * res.median_step_s, res.force_diff_max_n);
}

}  // namespace
