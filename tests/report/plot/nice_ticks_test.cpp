#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.h"
#include "report/plot/nice_ticks.h"

using namespace skinbot;
using namespace skinbot::report;

namespace {

/// True when step = m * 10^k with m in {1, 2, 5}.
bool isOneTwoFive(double step) {
  const double k = std::floor(std::log10(step) + 1e-12);
  const double m = step / std::pow(10.0, k);
  return std::abs(m - 1) < 1e-9 || std::abs(m - 2) < 1e-9 || std::abs(m - 5) < 1e-9;
}

void expectNice(const AxisTicks& t, double lo, double hi, bool fixed) {
  ASSERT_GE(t.values.size(), 2u);
  EXPECT_TRUE(isOneTwoFive(t.step)) << "step " << t.step;
  EXPECT_EQ(t.values.size(), t.labels.size());
  for (size_t i = 1; i < t.values.size(); ++i)
    EXPECT_NEAR(t.values[i] - t.values[i - 1], t.step, 1e-9 * t.step) << "ticks not evenly spaced";
  for (double v : t.values) {
    EXPECT_NEAR(std::remainder(v, t.step), 0.0, 1e-9 * t.step)
        << v << " is not a multiple of the step";
    EXPECT_GE(v, t.lo - 1e-12);
    EXPECT_LE(v, t.hi + 1e-12);
  }
  if (fixed) {
    EXPECT_EQ(t.lo, lo);
    EXPECT_EQ(t.hi, hi);
  } else {
    EXPECT_LE(t.values.front(), lo) << "first tick above the data";
    EXPECT_GE(t.values.back(), hi) << "last tick below the data";
    EXPECT_DOUBLE_EQ(t.lo, t.values.front());
    EXPECT_DOUBLE_EQ(t.hi, t.values.back());
  }
}

}  // namespace

TEST(PlotTicks, CoverDataWithOneTwoFiveStepsAndFourToTenTicks) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> exponent(-4.0, 5.0), unit(-1.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const double scale = std::pow(10.0, exponent(rng));
    double a = unit(rng) * scale, b = unit(rng) * scale;
    if (a > b) std::swap(a, b);
    if (b - a < 1e-9 * scale) continue;
    const AxisTicks t = niceTicks(a, b);
    SCOPED_TRACE("range [" + std::to_string(a) + ", " + std::to_string(b) + "]");
    expectNice(t, a, b, false);
    EXPECT_GE(t.values.size(), 4u);
    EXPECT_LE(t.values.size(), 10u);
  }
}

TEST(PlotTicks, KnownRanges) {
  // Torque limits +-1.96 N·m widened by 4%: -3..3 by 1 (step 2 would waste half the axis,
  // step 0.5 gives 11 ticks).
  const AxisTicks t = niceTicks(-2.04, 2.04);
  EXPECT_DOUBLE_EQ(t.step, 1.0);
  EXPECT_DOUBLE_EQ(t.values.front(), -3.0);
  EXPECT_DOUBLE_EQ(t.values.back(), 3.0);
  EXPECT_EQ(t.labels.front(), "-3");
  EXPECT_EQ(t.labels[3], "0");
  const AxisTicks n = niceTicks(-0.3, 0.02);
  EXPECT_EQ(n.labels.back(), "0.05");
  for (const std::string& l : n.labels) EXPECT_NE(l, "-0.00");
  const AxisTicks u = niceTicks(0.0, 100.0);
  EXPECT_DOUBLE_EQ(u.step, 20.0);
  EXPECT_EQ(u.labels.back(), "100");
}

TEST(PlotTicks, FixedRangeKeepsItsEnds) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> d(-50.0, 50.0);
  for (int trial = 0; trial < 500; ++trial) {
    double a = d(rng), b = d(rng);
    if (a > b) std::swap(a, b);
    if (b - a < 1e-3) continue;
    const AxisTicks t = niceTicks(a, b, true);
    expectNice(t, a, b, true);
    EXPECT_LE(t.values.size(), 10u);
  }
}

TEST(PlotTicks, ZeroWidthRangeIsWidened) {
  const AxisTicks t = niceTicks(3.0, 3.0);
  EXPECT_LT(t.values.front(), 3.0);
  EXPECT_GT(t.values.back(), 3.0);
  const AxisTicks z = niceTicks(0.0, 0.0);
  EXPECT_LT(z.values.front(), 0.0);
  EXPECT_GT(z.values.back(), 0.0);
}

TEST(PlotTicks, RejectsBadRanges) {
  EXPECT_THROW(niceTicks(1.0, 0.0), Error);
  EXPECT_THROW(niceTicks(0.0, NAN), Error);
  EXPECT_THROW(niceTicks(-INFINITY, 1.0), Error);
}
