#include "report/format_quantity.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "core/error.h"

namespace skinbot::report {
namespace {

/// An SI prefix: the number is divided by `factor` and `symbol` goes before the unit.
struct Prefix {
  double factor = 1.0;
  std::string_view symbol;
};

/// How a unit is written: its base (the unit the prefixes apply to, "g" for "kg"), how many
/// base units one SI unit is (1000 for kg -> g) and the largest prefix exponent allowed.
struct UnitRule {
  std::string_view base;
  double per_si = 1.0;
  int max_exponent = 9;
};

constexpr std::array<std::string_view, 10> kPrefixedUnits = {"m", "s",  "N", "Pa", "J",
                                                             "W", "Hz", "V", "A",  "N·m"};

/// The rule for `unit`, or none when the unit takes no prefix.
bool unitRule(std::string_view unit, UnitRule& rule) {
  if (unit == "kg") {
    rule = {"g", 1000.0, 3};  // grams below 1 kg, kilograms above, never megagrams
    return true;
  }
  if (std::find(kPrefixedUnits.begin(), kPrefixedUnits.end(), unit) == kPrefixedUnits.end())
    return false;
  rule = {unit, 1.0, 9};
  return true;
}

std::string_view prefixSymbol(int exponent) {
  switch (exponent) {
    case 9:
      return "G";
    case 6:
      return "M";
    case 3:
      return "k";
    case -3:
      return "m";
    case -6:
      return "µ";
    case -9:
      return "n";
    default:
      return "";
  }
}

/// Decimal exponent of `value` after rounding to `digits` significant digits (9.996 with 3
/// digits rounds to 10.0: exponent 1). `value` is finite and not zero.
int roundedExponent(double value, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*e", digits - 1, value);
  const char* e = std::strchr(buf, 'e');
  return e ? std::atoi(e + 1) : 0;
}

/// The prefix for a number of magnitude `magnitude` (in base units): the engineering exponent
/// that puts the rounded number in [1, 1000), clamped to [-9, max_exponent].
Prefix choosePrefix(double magnitude, int digits, int max_exponent) {
  if (!std::isfinite(magnitude) || magnitude == 0.0) return {};
  const int e = roundedExponent(magnitude, digits);
  const int e3 = std::clamp(static_cast<int>(std::floor(e / 3.0)) * 3, -9, max_exponent);
  return {std::pow(10.0, e3), prefixSymbol(e3)};
}

std::string superscript(int n) {
  static constexpr std::array<std::string_view, 10> kDigits = {"⁰", "¹", "²", "³", "⁴",
                                                               "⁵", "⁶", "⁷", "⁸", "⁹"};
  std::string out = n < 0 ? "⁻" : "";
  for (char c : std::to_string(std::abs(n))) out += kDigits[static_cast<size_t>(c - '0')];
  return out;
}

void trimZeros(std::string& s) {
  if (s.find('.') == std::string::npos) return;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
}

/// "n/a", "∞" or "-∞" for a value that is not finite.
std::string nonFinite(double v) {
  if (std::isnan(v)) return "n/a";
  return v > 0 ? "∞" : "-∞";
}

std::string joinUnit(std::string number, std::string_view prefix, std::string_view unit) {
  if (unit.empty()) return number;
  const bool no_space = unit == "°" || unit == "′" || unit == "″";
  number += no_space ? "" : " ";
  number += prefix;
  number += unit;
  return number;
}

}  // namespace

std::string formatSignificant(double value, int significant_digits, bool trim_zeros) {
  if (significant_digits < 1 || significant_digits > 15)
    throwBadInput("formatSignificant: significant_digits must be in [1, 15], got " +
                  std::to_string(significant_digits));
  if (!std::isfinite(value)) return nonFinite(value);
  if (value == 0.0) return "0";
  const int e = roundedExponent(value, significant_digits);
  char buf[400];
  if (e >= -4 && e < 6) {
    const int decimals = std::max(0, significant_digits - 1 - e);
    std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
    std::string s = buf;
    if (trim_zeros) trimZeros(s);
    return s;
  }
  std::snprintf(buf, sizeof buf, "%.*e", significant_digits - 1, value);
  std::string mantissa(buf, std::strchr(buf, 'e'));
  if (trim_zeros) trimZeros(mantissa);
  return mantissa + " × 10" + superscript(e);
}

std::string formatFixed(double value, int decimals) {
  if (decimals < 0 || decimals > 15)
    throwBadInput("formatFixed: decimals must be in [0, 15], got " + std::to_string(decimals));
  if (!std::isfinite(value)) return nonFinite(value);
  char buf[400];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s = buf;
  if (s[0] == '-' && s.find_first_of("123456789") == std::string::npos) s.erase(0, 1);
  return s;
}

std::string formatQuantity(double value_si, std::string_view unit, int significant_digits) {
  const double one[1] = {value_si};
  return formatQuantities(one, unit, " ", significant_digits);
}

std::string formatQuantities(std::span<const double> values_si, std::string_view unit,
                             std::string_view separator, int significant_digits) {
  if (values_si.empty()) return "";
  if (values_si.size() == 1 && std::isnan(values_si[0])) return "n/a";
  UnitRule rule;
  Prefix prefix;
  std::string_view written_unit = unit;
  if (unitRule(unit, rule)) {
    double largest = 0.0;
    for (double v : values_si)
      if (std::isfinite(v)) largest = std::max(largest, std::abs(v) * rule.per_si);
    prefix = choosePrefix(largest, significant_digits, rule.max_exponent);
    if (unit == "kg" && prefix.symbol == "k") {
      prefix.symbol = "";  // 1 kg and more: "kg", the unit as given
    } else {
      written_unit = rule.base;
    }
    prefix.factor /= rule.per_si;
  }
  // A list reads like a table column: the decimals of the largest value for all, so that a
  // coordinate of 1e-17 next to 0.2 m is "0", not "1.00 × 10⁻¹⁴".
  double largest = 0.0;
  for (double v : values_si)
    if (std::isfinite(v)) largest = std::max(largest, std::abs(v) / prefix.factor);
  const int e = largest > 0.0 ? roundedExponent(largest, significant_digits) : 0;
  const bool fixed = values_si.size() > 1 && e >= -4 && e < 6;
  const int decimals = std::max(0, significant_digits - 1 - e);
  std::string out;
  for (size_t i = 0; i < values_si.size(); ++i) {
    if (i) out += separator;
    const double v = values_si[i] / prefix.factor;
    out += fixed ? formatFixed(v, decimals) : formatSignificant(v, significant_digits);
  }
  return joinUnit(out, prefix.symbol, written_unit);
}

std::optional<KeyUnit> unitFromKey(std::string_view key) {
  struct Suffix {
    std::string_view suffix, unit;
    double factor;
  };
  // Longest first, so that "_kg_m3" is not read as "_m3" and "_mm" not as "_m".
  static constexpr Suffix kSuffixes[] = {
      {"_kg_m3", "kg/m³", 1.0}, {"_kgm2", "kg·m²", 1.0}, {"_cm2", "cm²", 1.0}, {"_cm3", "cm³", 1.0},
      {"_deg", "°", 1.0},       {"_pct", "%", 1.0},      {"_m2", "m²", 1.0},   {"_m3", "m³", 1.0},
      {"_mm", "m", 1e-3},       {"_ms", "s", 1e-3},      {"_kg", "kg", 1.0},   {"_pa", "Pa", 1.0},
      {"_nm", "N·m", 1.0},      {"_hz", "Hz", 1.0},      {"_m", "m", 1.0},     {"_s", "s", 1.0},
      {"_n", "N", 1.0},         {"_j", "J", 1.0},        {"_w", "W", 1.0},     {"_v", "V", 1.0}};
  for (const Suffix& s : kSuffixes)
    if (key.size() > s.suffix.size() && key.ends_with(s.suffix))
      return KeyUnit{key.substr(0, key.size() - s.suffix.size()), s.unit, s.factor};
  return std::nullopt;
}

}  // namespace skinbot::report
