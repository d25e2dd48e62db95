// parseTolerance: accepted forms, defaults kept, and errors that name the bad item.
#include "report/imgdiff/parse_tolerance.h"

#include <gtest/gtest.h>

#include "core/error.h"

using namespace skinbot;
using namespace skinbot::report;

namespace {

std::string errorOf(const std::string& spec) {
  try {
    parseTolerance(spec);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput) << spec;
    return e.what();
  }
  ADD_FAILURE() << "no error for \"" << spec << "\"";
  return {};
}

}  // namespace

TEST(ParseTolerance, BareFractionAndPercentage) {
  const DiffOptions defaults;
  const DiffOptions a = parseTolerance("0.001");
  EXPECT_DOUBLE_EQ(a.max_diff_fraction, 0.001);
  EXPECT_EQ(a.min_ssim, defaults.min_ssim);
  EXPECT_EQ(a.threshold, defaults.threshold);
  EXPECT_EQ(a.detect_antialiasing, defaults.detect_antialiasing);
  EXPECT_DOUBLE_EQ(parseTolerance("0.5%").max_diff_fraction, 0.005);
  EXPECT_DOUBLE_EQ(parseTolerance(" 2 % ").max_diff_fraction, 0.02);
  EXPECT_DOUBLE_EQ(parseTolerance("1e-4").max_diff_fraction, 1e-4);
  EXPECT_DOUBLE_EQ(parseTolerance("0").max_diff_fraction, 0.0);
  EXPECT_DOUBLE_EQ(parseTolerance("100%").max_diff_fraction, 1.0);
}

TEST(ParseTolerance, KeyedItems) {
  const DiffOptions s = parseTolerance("ssim:0.995");
  EXPECT_DOUBLE_EQ(s.min_ssim, 0.995);
  EXPECT_DOUBLE_EQ(s.max_diff_fraction, DiffOptions{}.max_diff_fraction);

  const DiffOptions c = parseTolerance("px:0.002, ssim:0.98 ,threshold:0.2,aa:off");
  EXPECT_DOUBLE_EQ(c.max_diff_fraction, 0.002);
  EXPECT_DOUBLE_EQ(c.min_ssim, 0.98);
  EXPECT_DOUBLE_EQ(c.threshold, 0.2);
  EXPECT_FALSE(c.detect_antialiasing);

  EXPECT_DOUBLE_EQ(parseTolerance("px:0.25%").max_diff_fraction, 0.0025);
  EXPECT_EQ(parseTolerance("ssim:off").min_ssim, -1.0);
  EXPECT_TRUE(parseTolerance("aa:on").detect_antialiasing);
  EXPECT_EQ(DiffOptions{}.blob_erosion, 3);
  EXPECT_EQ(parseTolerance("blob:5").blob_erosion, 5);
  EXPECT_EQ(parseTolerance("blob:1,px:2%").blob_erosion, 1);
  EXPECT_EQ(parseTolerance("blob:off").blob_erosion, 0);
}

TEST(ParseTolerance, StartsFromTheGivenBase) {
  DiffOptions base;
  base.threshold = 0.3;
  base.min_ssim = 0.5;
  const DiffOptions o = parseTolerance("px:0.01", base);
  EXPECT_DOUBLE_EQ(o.threshold, 0.3);
  EXPECT_DOUBLE_EQ(o.min_ssim, 0.5);
  EXPECT_DOUBLE_EQ(o.max_diff_fraction, 0.01);
}

TEST(ParseTolerance, BadStringsNameTheProblem) {
  EXPECT_NE(errorOf("").find("empty tolerance"), std::string::npos);
  EXPECT_NE(errorOf("abc").find("\"abc\" is not a number"), std::string::npos);
  EXPECT_NE(errorOf("0.1x").find("is not a number"), std::string::npos);
  EXPECT_NE(errorOf("1.5").find("outside [0, 1]"), std::string::npos);
  EXPECT_NE(errorOf("-0.1").find("outside [0, 1]"), std::string::npos);
  EXPECT_NE(errorOf("150%").find("outside [0, 100]"), std::string::npos);
  EXPECT_NE(errorOf("%").find("is not a number"), std::string::npos);
  EXPECT_NE(errorOf("nan").find("is not a number"), std::string::npos);
  EXPECT_NE(errorOf("inf%").find("is not a number"), std::string::npos);
  EXPECT_NE(errorOf("ssim:1.2").find("SSIM 1.2 is outside [-1, 1]"), std::string::npos);
  EXPECT_NE(errorOf("threshold:2").find("threshold 2 is outside [0, 1]"), std::string::npos);
  EXPECT_NE(errorOf("colour:0.1").find("unknown key \"colour\""), std::string::npos);
  EXPECT_NE(errorOf("px:0.1,px:0.2").find("given twice"), std::string::npos);
  EXPECT_NE(errorOf("px:0.1,").find("empty item"), std::string::npos);
  EXPECT_NE(errorOf("0.1,ssim:0.9").find("missing \"key:\""), std::string::npos);
  EXPECT_NE(errorOf("aa:maybe").find("not on/off"), std::string::npos);
  EXPECT_NE(errorOf("ssim:").find("\"\" is not a number"), std::string::npos);
  EXPECT_NE(errorOf("px:++1").find("is not a number"), std::string::npos);
  EXPECT_NE(errorOf("blob:4").find("blob erosion 4 is not an odd whole number"), std::string::npos);
  EXPECT_NE(errorOf("blob:2.5").find("not an odd whole number"), std::string::npos);
  EXPECT_NE(errorOf("blob:0").find("blob erosion 0 is outside [1, 99]"), std::string::npos);
  EXPECT_NE(errorOf("blob:x").find("\"x\" is not a number"), std::string::npos);
  // Every message quotes the whole specification and the accepted syntax.
  const std::string m = errorOf("px:0.1,ssim:zz");
  EXPECT_NE(m.find("tolerance \"px:0.1,ssim:zz\""), std::string::npos) << m;
  EXPECT_NE(m.find("item \"ssim:zz\""), std::string::npos) << m;
  EXPECT_NE(m.find("px:<fraction|percent>"), std::string::npos) << m;
}
