#include "report/format_quantity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"

using namespace skinbot;
using namespace skinbot::report;

namespace {

const std::string kTimesTen = " × 10";

/// Reads back a number written by formatSignificant ("1.42", "-2.50 × 10⁻⁹").
double readBack(const std::string& s) {
  const size_t x = s.find(kTimesTen);
  const double mantissa = std::stod(s.substr(0, x));
  if (x == std::string::npos) return mantissa;
  // Exponent in superscript digits: ⁻ is U+207B, ¹²³ are Latin-1, the others U+2070...
  static const std::vector<std::string> kDigits = {"⁰", "¹", "²", "³", "⁴",
                                                   "⁵", "⁶", "⁷", "⁸", "⁹"};
  std::string rest = s.substr(x + kTimesTen.size());
  int sign = 1, e = 0;
  if (rest.rfind("⁻", 0) == 0) {
    sign = -1;
    rest = rest.substr(std::string("⁻").size());
  }
  while (!rest.empty()) {
    bool found = false;
    for (int d = 0; d < 10 && !found; ++d)
      if (rest.rfind(kDigits[d], 0) == 0) {
        e = 10 * e + d;
        rest = rest.substr(kDigits[d].size());
        found = true;
      }
    if (!found) ADD_FAILURE() << "not a superscript exponent in '" << s << "'";
    if (!found) break;
  }
  return mantissa * std::pow(10.0, sign * e);
}

/// Significant digits written in the mantissa of `s` (leading zeros do not count).
int significantDigits(const std::string& s) {
  const std::string m = s.substr(0, s.find(kTimesTen));
  int n = 0;
  bool started = false;
  for (char c : m) {
    if (c < '0' || c > '9') continue;
    if (c != '0') started = true;
    if (started) ++n;
  }
  return n;
}

}  // namespace

TEST(FormatQuantity, RoundsToSignificantDigits) {
  EXPECT_EQ(formatSignificant(0.0014240974939359224), "0.00142");
  EXPECT_EQ(formatSignificant(11.064922052856234), "11.1");
  EXPECT_EQ(formatSignificant(3.9), "3.90");
  EXPECT_EQ(formatSignificant(3.9, 3, true), "3.9");
  EXPECT_EQ(formatSignificant(0.125, 2), "0.12");  // an exact binary tie rounds to even (printf)
  EXPECT_EQ(formatSignificant(9.996), "10.0");     // rounding carries into a new digit
  EXPECT_EQ(formatSignificant(0.00099996), "0.00100");
  EXPECT_EQ(formatSignificant(14152.0), "14152");  // integer digits are not zeroed
  EXPECT_EQ(formatSignificant(123456.7), "123457");
  EXPECT_EQ(formatSignificant(1.0, 1), "1");
}

TEST(FormatQuantity, NegativeZeroAndNotANumber) {
  EXPECT_EQ(formatSignificant(-1.96), "-1.96");
  EXPECT_EQ(formatSignificant(-0.0042), "-0.00420");
  EXPECT_EQ(formatSignificant(0.0), "0");
  EXPECT_EQ(formatSignificant(-0.0), "0");
  EXPECT_EQ(formatSignificant(std::nan("")), "n/a");
  EXPECT_EQ(formatSignificant(std::numeric_limits<double>::infinity()), "∞");
  EXPECT_EQ(formatSignificant(-std::numeric_limits<double>::infinity()), "-∞");
  EXPECT_EQ(formatFixed(-0.0004, 3), "0.000");  // never "-0.000"
  EXPECT_EQ(formatFixed(-0.0006, 3), "-0.001");
  EXPECT_EQ(formatFixed(1e-17, 3), "0.000");
  EXPECT_EQ(formatFixed(std::nan(""), 2), "n/a");
  EXPECT_EQ(formatQuantity(std::nan(""), "m"), "n/a");
  EXPECT_EQ(formatQuantity(0.0, "m"), "0 m");
  EXPECT_EQ(formatQuantity(-0.0042, "m"), "-4.20 mm");
}

TEST(FormatQuantity, VerySmallAndVeryLargeUsePowersOfTen) {
  EXPECT_EQ(formatSignificant(1e-4), "0.000100");  // the smallest plain decimal
  EXPECT_EQ(formatSignificant(9.9e-5), "9.90 × 10⁻⁵");
  EXPECT_EQ(formatSignificant(2.5e-9), "2.50 × 10⁻⁹");
  EXPECT_EQ(formatSignificant(-2.5e-12), "-2.50 × 10⁻¹²");
  EXPECT_EQ(formatSignificant(999499.0), "999499");  // plain below 10⁶ after rounding
  EXPECT_EQ(formatSignificant(999999.0), "1.00 × 10⁶");
  EXPECT_EQ(formatSignificant(2.5e6), "2.50 × 10⁶");
  EXPECT_EQ(formatSignificant(1e-7, 3, true), "1 × 10⁻⁷");
  EXPECT_EQ(formatSignificant(6.02214076e23, 4), "6.022 × 10²³");
  EXPECT_EQ(formatQuantity(2.5e-9, "kg·m²"), "2.50 × 10⁻⁹ kg·m²");
}

TEST(FormatQuantity, ReadsBackWithinHalfAUnitInTheLastDigit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> log10_mag(-12.0, 12.0), sign(-1.0, 1.0);
  for (int i = 0; i < 4000; ++i) {
    const double v = (sign(rng) < 0 ? -1.0 : 1.0) * std::pow(10.0, log10_mag(rng));
    for (int digits : {1, 2, 3, 4, 6}) {
      const std::string s = formatSignificant(v, digits);
      const double back = readBack(s);
      // Half a unit in the last significant place, relative to |v| (plus float slack).
      const double ulp = std::pow(10.0, std::floor(std::log10(std::abs(v))) - digits + 1);
      ASSERT_LE(std::abs(back - v), 0.5 * ulp * (1 + 1e-9) + 1e-300) << v << " -> " << s;
      // Exactly `digits` significant digits, except integers, which keep all of theirs.
      if (std::abs(back) < std::pow(10.0, digits) || s.find(kTimesTen) != std::string::npos)
        ASSERT_EQ(significantDigits(s), digits) << v << " -> " << s;
      // The same digits whatever the sign.
      ASSERT_EQ(formatSignificant(-v, digits), s[0] == '-' ? s.substr(1) : "-" + s);
    }
  }
}

TEST(FormatQuantity, PicksAnSiPrefixWhereTheUnitTakesOne) {
  EXPECT_EQ(formatQuantity(0.0014240974939359224, "m"), "1.42 mm");
  EXPECT_EQ(formatQuantity(0.0014240974939359224, "m³"), "0.00142 m³");  // no prefix on m³
  EXPECT_EQ(formatQuantity(0.004, "m"), "4.00 mm");
  EXPECT_EQ(formatQuantity(0.9996, "m"), "1.00 m");  // rounding decides the prefix
  EXPECT_EQ(formatQuantity(999.6, "m"), "1.00 km");
  EXPECT_EQ(formatQuantity(2.1e-6, "m"), "2.10 µm");
  EXPECT_EQ(formatQuantity(5e5, "Pa"), "500 kPa");
  EXPECT_EQ(formatQuantity(2e9, "Pa"), "2.00 GPa");
  EXPECT_EQ(formatQuantity(3e12, "Pa"), "3000 GPa");  // no prefix beyond G
  EXPECT_EQ(formatQuantity(1.96, "N·m"), "1.96 N·m");
  EXPECT_EQ(formatQuantity(0.085, "s"), "85.0 ms");
  EXPECT_EQ(formatQuantity(3.9, "kg"), "3.90 kg");
  EXPECT_EQ(formatQuantity(0.052, "kg"), "52.0 g");
  EXPECT_EQ(formatQuantity(5e-5, "kg"), "50.0 mg");
  EXPECT_EQ(formatQuantity(1500.0, "kg"), "1500 kg");  // never Mg
  EXPECT_EQ(formatQuantity(11.064922052856234, "°"), "11.1°");
  EXPECT_EQ(formatQuantity(1100.0, "kg/m³"), "1100 kg/m³");
  EXPECT_EQ(formatQuantity(12.5, "%"), "12.5 %");
  EXPECT_EQ(formatQuantity(0.5, ""), "0.500");
  EXPECT_EQ(formatQuantity(0.0042, "m", 2), "4.2 mm");
}

TEST(FormatQuantity, ListsShareOnePrefixAndTheDecimalsOfTheLargest) {
  const std::vector<double> size = {0.281, 0.19, 0.114};
  EXPECT_EQ(formatQuantities(size, "m", " × "), "281 × 190 × 114 mm");
  const std::vector<double> p = {0.2, 1e-17, -0.05};
  EXPECT_EQ(formatQuantities(p, "m", ", "), "200, 0, -50 mm");
  const std::vector<double> cow = {1.0, 0.412, 0.731};
  EXPECT_EQ(formatQuantities(cow, "m", ", "), "1.00, 0.41, 0.73 m");
  const std::vector<double> tiny = {2e-9, 1e-9};
  EXPECT_EQ(formatQuantities(tiny, "m³", ", "), "2.00 × 10⁻⁹, 1.00 × 10⁻⁹ m³");
  const std::vector<double> gap = {0.001, std::nan("")};
  EXPECT_EQ(formatQuantities(gap, "m", ", "), "1.00, n/a mm");
  EXPECT_EQ(formatQuantities({}, "m"), "");
}

TEST(FormatQuantity, UnitSuffixesOfKeys) {
  struct Case {
    const char* key;
    const char* name;
    const char* unit;
    double factor;
  };
  for (const Case& c :
       {Case{"density_kg_m3", "density", "kg/m³", 1.0},
        Case{"skin_volume_m3", "skin_volume", "m³", 1.0},
        Case{"thickness_mm", "thickness", "m", 1e-3}, Case{"thickness_m", "thickness", "m", 1.0},
        Case{"step_time_ms", "step_time", "s", 1e-3}, Case{"timestep_s", "timestep", "s", 1.0},
        Case{"torque_limit_nm", "torque_limit", "N·m", 1.0}, Case{"weight_n", "weight", "N", 1.0},
        Case{"inertia_kgm2", "inertia", "kg·m²", 1.0},
        Case{"min_dihedral_deg", "min_dihedral", "°", 1.0},
        Case{"area_added_cm2", "area_added", "cm²", 1.0}}) {
    const auto ku = unitFromKey(c.key);
    ASSERT_TRUE(ku) << c.key;
    EXPECT_EQ(ku->name, c.name) << c.key;
    EXPECT_EQ(ku->unit, c.unit) << c.key;
    EXPECT_DOUBLE_EQ(ku->factor, c.factor) << c.key;
  }
  for (const char* key :
       {"m", "_m", "skin_vertices", "has_pieces", "joints", "step_time_ms_median", "material", ""})
    EXPECT_FALSE(unitFromKey(key)) << key;
}

TEST(FormatQuantity, RejectsDigitsOutOfRange) {
  EXPECT_THROW(formatSignificant(1.0, 0), Error);
  EXPECT_THROW(formatSignificant(1.0, 16), Error);
  EXPECT_THROW(formatFixed(1.0, -1), Error);
  EXPECT_THROW(formatQuantity(1.0, "m", 0), Error);
}
