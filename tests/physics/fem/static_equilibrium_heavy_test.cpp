// Finer cantilever levels (heavy) for both cube splits. Default: levels 2, 4, 6 (~2 s);
// SKINBOT_FULL=1: 4, 6, 8, 10 (level 10 = 100x10x10 cells, 33k dofs; ~20 s on 2 cores).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "physics/fem/cantilever_fixture.h"

using namespace skinbot;

TEST(CantileverHeavy, TipDeflectionConvergesUnderRefinement) {
  const char* full = std::getenv("SKINBOT_FULL");
  const bool is_full = full && std::string(full) == "1";
  const std::vector<int> levels =
      is_full ? std::vector<int>{4, 6, 8, 10} : std::vector<int>{2, 4, 6};
  const test::Cantilever beam;
  const double w_eb = beam.eulerBernoulliTip();
  for (auto split : {mesh::CubeSplit::kFiveTets, mesh::CubeSplit::kSixTets}) {
    double previous_error = 1e300;
    for (int m : levels) {
      const double w = beam.staticTip(m, split);
      ASSERT_TRUE(std::isfinite(w));
      const double error = std::abs(w - w_eb) / w_eb;
      std::printf("cantilever level %d (%s): tip/EB = %.4f\n", m,
                  split == mesh::CubeSplit::kFiveTets ? "5 tets" : "6 tets", w / w_eb);
      EXPECT_LT(error, previous_error);
      previous_error = error;
    }
    // Measured: 5 tets 0.948 / 0.981 of EB at levels 6 / 10, Kuhn 6 tets 0.894 / 0.959.
    const bool five = split == mesh::CubeSplit::kFiveTets;
    EXPECT_LT(previous_error, is_full ? (five ? 0.03 : 0.06) : (five ? 0.07 : 0.12));
  }
}
