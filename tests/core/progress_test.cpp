#include "core/progress.h"

#include <gtest/gtest.h>

#include <string>

namespace {

using skinbot::formatDuration;
using skinbot::Progress;

TEST(Progress, FormatsDurations) {
  EXPECT_EQ(formatDuration(0.42), "0.4 s");
  EXPECT_EQ(formatDuration(12.4), "12 s");
  EXPECT_EQ(formatDuration(185.0), "3 min 05 s");
  EXPECT_EQ(formatDuration(3720.0), "1 h 02 min");
  EXPECT_EQ(formatDuration(-1.0), "?");
}

TEST(Progress, CountsAndEstimatesTheTimeLeft) {
  Progress p("test: items", 10);
  EXPECT_LT(p.etaSeconds(), 0.0);  // unknown before the first item
  p.step(4);
  EXPECT_EQ(p.count(), 4);
  EXPECT_GE(p.etaSeconds(), 0.0);
  p.step();
  EXPECT_EQ(p.count(), 5);
  ::testing::internal::CaptureStderr();
  p.done();
  p.done();  // once only
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("test: items: 5 of 10 in "), std::string::npos) << err;
  EXPECT_EQ(err.find("test: items", err.find("test: items") + 1), std::string::npos) << err;
}

}  // namespace
