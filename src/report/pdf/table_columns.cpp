#include "report/pdf/table_columns.h"

#include <algorithm>

namespace skinbot::report {

std::vector<double> tableColumnWidths(const std::vector<ColumnExtent>& cols, double available) {
  const size_t n = cols.size();
  std::vector<double> one(n), base(n), word(n), w(n);
  double sum_one = 0, sum_base = 0, sum_word = 0;
  for (size_t c = 0; c < n; ++c) {
    word[c] = cols[c].word;
    base[c] = std::max(cols[c].body, word[c]);
    one[c] = std::max(base[c], cols[c].header);
    sum_one += one[c];
    sum_base += base[c];
    sum_word += word[c];
  }
  if (n == 0) return w;
  if (sum_one <= available) {
    const double f = sum_one >= 0.5 * available ? available / sum_one : 1.0;
    for (size_t c = 0; c < n; ++c) w[c] = one[c] * f;
    return w;
  }
  if (sum_base <= available) {
    for (size_t c = 0; c < n; ++c) w[c] = base[c];
    double spare = available - sum_base;
    std::vector<size_t> order(n);
    for (size_t c = 0; c < n; ++c) order[c] = c;
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return one[a] - base[a] < one[b] - base[b]; });
    std::vector<bool> wrapped(n, false);
    for (size_t c : order) {
      if (one[c] - base[c] <= spare) {
        spare -= one[c] - base[c];
        w[c] = one[c];
      } else {
        wrapped[c] = true;
      }
    }
    for (size_t c : order) {
      if (!wrapped[c]) continue;
      const double give = std::min(spare, std::max(0.0, cols[c].header_two_lines - base[c]));
      w[c] += give;
      spare -= give;
    }
    double stretchable = 0;
    for (size_t c = 0; c < n; ++c)
      if (!wrapped[c]) stretchable += w[c];
    for (size_t c = 0; c < n; ++c)
      if (!wrapped[c] && stretchable > 0) w[c] += spare * w[c] / stretchable;
    return w;
  }
  if (sum_word <= available) {
    const double f = (available - sum_word) / std::max(1e-9, sum_base - sum_word);
    for (size_t c = 0; c < n; ++c) w[c] = word[c] + (base[c] - word[c]) * f;
    return w;
  }
  for (size_t c = 0; c < n; ++c) w[c] = word[c] * available / sum_word;
  return w;
}

}  // namespace skinbot::report
