#pragma once
/// "Nice" axis ticks: steps of 1, 2 or 5 times a power of ten.
#include <string>
#include <vector>

namespace skinbot::report {

/// Ticks of one axis.
struct AxisTicks {
  double lo = 0.0;                  ///< axis range start (a tick unless the range was fixed)
  double hi = 1.0;                  ///< axis range end
  double step = 0.1;                ///< distance between ticks: {1, 2, 5} x 10^k
  std::vector<double> values;       ///< tick positions, increasing, all within [lo, hi]
  std::vector<std::string> labels;  ///< one label per value, same decimals for all
};

/// Options for niceTicks.
struct NiceTicksOptions {
  int min_ticks = 4;     ///< fewest ticks wanted (inclusive)
  int max_ticks = 10;    ///< most ticks wanted (inclusive)
  int target_ticks = 6;  ///< preferred count; the step whose count is nearest wins
};

/// Ticks for data in [data_lo, data_hi].
///
/// fixed == false: the axis range is widened to whole multiples of the step, so the first
/// tick is <= data_lo and the last >= data_hi ("ticks cover the data range"); the step is the
/// 1-2-5 step whose tick count is nearest options.target_ticks within [min_ticks, max_ticks].
/// fixed == true: the range is exactly [data_lo, data_hi] and the ticks are the multiples of
/// the chosen step inside it.
/// A zero-width range is widened around its value (by 1 for 0, else by 10% of |value|).
/// Preconditions: finite inputs, data_lo <= data_hi (throws Error(kBadInput) otherwise).
AxisTicks niceTicks(double data_lo, double data_hi, bool fixed = false,
                    const NiceTicksOptions& options = {});

/// Formats `value` with `decimals` digits after the point (no "-0").
std::string formatTick(double value, int decimals);

}  // namespace skinbot::report
