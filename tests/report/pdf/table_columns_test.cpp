#include <gtest/gtest.h>

#include <numeric>
#include <random>

#include "report/pdf/table_columns.h"

using namespace skinbot::report;

TEST(PdfTableColumns, NeverWiderThanAvailableAndBodyStaysOnOneLineWhenPossible) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> d(10.0, 160.0);
  std::uniform_int_distribution<int> ncols(1, 8);
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<ColumnExtent> cols(static_cast<size_t>(ncols(rng)));
    for (ColumnExtent& c : cols) {
      c.word = d(rng) * 0.3;
      c.body = std::max(c.word, d(rng));
      c.header = std::max(c.word * 0.5, d(rng));
    }
    const double avail = 480.0;
    const std::vector<double> w = tableColumnWidths(cols, avail);
    ASSERT_EQ(w.size(), cols.size());
    EXPECT_LE(std::accumulate(w.begin(), w.end(), 0.0), avail + 1e-9);
    double sum_body = 0, sum_word = 0, sum_one = 0;
    for (const ColumnExtent& c : cols) {
      sum_body += std::max(c.body, c.word);
      sum_word += c.word;
      sum_one += std::max({c.body, c.word, c.header});
    }
    for (size_t i = 0; i < cols.size(); ++i) {
      EXPECT_GT(w[i], 0.0);
      if (sum_one <= avail)
        EXPECT_GE(w[i], std::max({cols[i].body, cols[i].word, cols[i].header}) - 1e-9);
      if (sum_body <= avail)
        EXPECT_GE(w[i], std::max(cols[i].body, cols[i].word) - 1e-9) << "body cell wraps";
      if (sum_word <= avail) EXPECT_GE(w[i], cols[i].word - 1e-9) << "a word is cut";
    }
  }
}

TEST(PdfTableColumns, SmallTablesKeepTheirWidthLargeOnesStretch) {
  const std::vector<double> small = tableColumnWidths({{50, 60, 20}, {40, 30, 20}}, 480);
  EXPECT_DOUBLE_EQ(small[0] + small[1], 100.0);
  const std::vector<double> big = tableColumnWidths({{150, 160, 20}, {140, 130, 20}}, 480);
  EXPECT_DOUBLE_EQ(big[0] + big[1], 480.0);
  EXPECT_NEAR(big[0] / big[1], 160.0 / 140.0, 1e-12);
}
