// Cantilever under its own weight against Euler-Bernoulli: linear tets lock in bending, so the
// tip deflection must approach w = q L^4 / (8 E I) from below as the mesh is refined.
#include <gtest/gtest.h>

#include <cstdio>

#include "physics/fem/backward_euler.h"
#include "physics/fem/cantilever_fixture.h"

using namespace skinbot;
using namespace skinbot::physics::fem;

TEST(Cantilever, TipDeflectionConvergesToEulerBernoulli) {
  const test::Cantilever beam;
  const double w_eb = beam.eulerBernoulliTip();
  double previous_error = 1e300;
  for (int m : {1, 2, 4}) {
    const double w = beam.staticTip(m, mesh::CubeSplit::kFiveTets);
    ASSERT_TRUE(std::isfinite(w)) << "static solve did not converge at level " << m;
    const double error = std::abs(w - w_eb) / w_eb;
    std::printf(
        "cantilever level %d (%dx%dx%d cells, 5 tets each): tip %.4e m, EB %.4e m, "
        "ratio %.4f\n",
        m, 10 * m, m, m, w, w_eb, w / w_eb);
    EXPECT_LT(error, previous_error) << "error did not decrease at level " << m;
    previous_error = error;
  }
  EXPECT_LT(previous_error, 0.15);
}

TEST(Cantilever, DampedBackwardEulerSettlesToTheStaticSolution) {
  const test::Cantilever beam;
  const FemModel model = beam.model(2, mesh::CubeSplit::kFiveTets);
  FemData stat(model);
  ASSERT_TRUE(solveStatic(model, stat).converged);
  FemData dyn(model);
  // Large steps: backward Euler's numerical damping settles the beam quickly.
  for (int s = 0; s < 40; ++s) ASSERT_TRUE(step(model, dyn, 0.5).converged);
  EXPECT_LT((dyn.x - stat.x).lpNorm<Eigen::Infinity>(), 1e-6 * beam.tipDeflection(model, stat));
  EXPECT_LT(dyn.v.lpNorm<Eigen::Infinity>(), 1e-6);
}
