#include "report/plot/nice_ticks.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.h"

namespace skinbot::report {
namespace {

/// Tick count of step `s` over [lo, hi]: covering ticks when !fixed, inner ticks otherwise.
int tickCount(double lo, double hi, double s, bool fixed) {
  const double eps = 1e-9;
  const double a = fixed ? std::ceil(lo / s - eps) : std::floor(lo / s + eps);
  const double b = fixed ? std::floor(hi / s + eps) : std::ceil(hi / s - eps);
  return static_cast<int>(b - a) + 1;
}

}  // namespace

std::string formatTick(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s(buf);
  // "-0.00" -> "0.00"
  bool all_zero = true;
  for (char c : s)
    if (c != '-' && c != '0' && c != '.') all_zero = false;
  if (all_zero && !s.empty() && s[0] == '-') s.erase(0, 1);
  return s;
}

AxisTicks niceTicks(double data_lo, double data_hi, bool fixed, const NiceTicksOptions& options) {
  if (!std::isfinite(data_lo) || !std::isfinite(data_hi))
    throwBadInput("niceTicks: axis range must be finite");
  if (data_lo > data_hi) throwBadInput("niceTicks: axis range start is above its end");
  if (options.min_ticks < 2 || options.max_ticks < options.min_ticks)
    throwBadInput("niceTicks: need 2 <= min_ticks <= max_ticks");
  double lo = data_lo, hi = data_hi;
  if (hi - lo <= std::abs(hi) * 1e-12 + std::numeric_limits<double>::min()) {
    const double pad = lo == 0.0 ? 1.0 : 0.1 * std::abs(lo);
    lo -= pad;
    hi += pad;
  }
  // Candidate steps from a step that gives too many ticks up to one that gives too few.
  const double raw = (hi - lo) / options.target_ticks;
  const int base = static_cast<int>(std::floor(std::log10(raw))) - 1;
  const double mult[3] = {1.0, 2.0, 5.0};
  double best_step = 0.0;
  double best_score = std::numeric_limits<double>::infinity();
  for (int k = base; k <= base + 3; ++k) {
    for (double m : mult) {
      const double s = m * std::pow(10.0, k);
      const int n = tickCount(lo, hi, s, fixed);
      if (n < options.min_ticks || n > options.max_ticks) continue;
      // Near the target count, and little axis wasted beyond the data (covering ticks).
      const double axis = fixed ? hi - lo : (n - 1) * s;
      const double score = std::abs(n - options.target_ticks) + 10.0 * (1.0 - (hi - lo) / axis) +
                           0.01 * (n > options.target_ticks);
      if (score < best_score) {
        best_score = score;
        best_step = s;
      }
    }
  }
  if (best_step == 0.0) {
    // A fixed range can be so narrow relative to 1-2-5 steps that no count fits; take the
    // step with the most ticks not above max_ticks.
    for (int k = base + 3; k >= base - 1 && best_step == 0.0; --k)
      for (int i = 2; i >= 0; --i) {
        const double s = mult[i] * std::pow(10.0, k);
        if (tickCount(lo, hi, s, fixed) >= 2) {
          best_step = s;
          break;
        }
      }
    if (best_step == 0.0) throwInternal("niceTicks: no step found");
  }
  AxisTicks t;
  t.step = best_step;
  const double eps = 1e-9;
  const long long a = static_cast<long long>(fixed ? std::ceil(lo / best_step - eps)
                                                   : std::floor(lo / best_step + eps));
  const long long b = static_cast<long long>(fixed ? std::floor(hi / best_step + eps)
                                                   : std::ceil(hi / best_step - eps));
  t.lo = fixed ? lo : static_cast<double>(a) * best_step;
  t.hi = fixed ? hi : static_cast<double>(b) * best_step;
  const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(best_step) + 1e-9)));
  for (long long i = a; i <= b; ++i) {
    double v = static_cast<double>(i) * best_step;
    if (std::abs(v) < best_step * 1e-9) v = 0.0;
    if (fixed) v = std::min(std::max(v, lo), hi);
    t.values.push_back(v);
    t.labels.push_back(formatTick(v, decimals));
  }
  return t;
}

}  // namespace skinbot::report
