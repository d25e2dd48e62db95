#pragma once
/// Numbers as a reader wants them in a report: a few significant digits, an SI prefix where
/// the unit takes one, "n/a" for what is not a number. Every report (design, run, simulation)
/// formats its figures through these functions, so one quantity reads the same in tables and
/// in text.
///
/// Written forms (significant_digits = 3):
///   1.4240974939359224e-3 m  -> "1.42 mm"        (formatQuantity, prefixed unit)
///   1.4240974939359224e-3 m³ -> "0.00142 m³"     (formatQuantity, unit without prefixes)
///   11.064922052856234 °     -> "11.1°"          (no space before °)
///   2.5e-9 kg·m²             -> "2.50 × 10⁻⁹ kg·m²"
///   14152                    -> "14152"          (integer digits are never replaced by zeros)
/// Negative numbers take an ASCII '-', so the text can be copied into a calculator or a test.
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace skinbot::report {

/// `value` rounded to `significant_digits` (in [1, 15]) significant digits.
///
/// Plain decimal for 1e-4 <= |value| < 1e6 after rounding ("0.000142", "3.90", "12.4",
/// "14152": integer digits are kept in full), otherwise "m × 10ⁿ" with superscript digits
/// ("1.42 × 10⁻⁵", "2.50 × 10⁶"). Trailing zeros are significant and kept ("3.90") unless
/// `trim_zeros` ("3.9", "1 × 10⁻⁷"). 0 gives "0"; NaN "n/a"; ±infinity "∞" / "-∞".
/// Throws Error(kBadInput) for significant_digits outside [1, 15].
std::string formatSignificant(double value, int significant_digits = 3, bool trim_zeros = false);

/// `value` with exactly `decimals` (in [0, 15]) digits after the point ("0.052" for 3), as a
/// table column in a fixed unit wants it; never "-0.00". NaN gives "n/a", ±infinity "∞" / "-∞".
/// Throws Error(kBadInput) for decimals outside [0, 15].
std::string formatFixed(double value, int decimals);

/// `value_si` in the SI unit `unit` as "<number> <unit>" with `significant_digits` digits.
///
/// unit: "m", "s", "N", "Pa", "J", "W", "Hz", "V", "A", "N·m" and "kg" take the SI prefix that
/// puts the number in [1, 1000) (engineering prefixes n, µ, m, k, M, G; kg below 1 kg is
/// written in g, from 1 kg in kg, never in Mg); any other unit ("m²", "m³", "kg/m³", "°",
/// "%", "", ...) is written as given, with no prefix. "°" follows the number without a space,
/// an empty unit gives the number alone. NaN gives "n/a" (no unit).
/// Examples: (0.0042, "m") -> "4.20 mm"; (5e5, "Pa") -> "500 kPa"; (0.052, "kg") -> "52.0 g";
/// (3.9, "kg") -> "3.90 kg"; (0.00142, "m³") -> "0.00142 m³".
std::string formatQuantity(double value_si, std::string_view unit, int significant_digits = 3);

/// Several values of one quantity with one prefix, chosen for the largest magnitude, and the
/// unit written once at the end: ({0.281, 0.19, 0.114}, "m", " × ") -> "281 × 190 × 114 mm".
/// The values share the decimals of the largest one, as in a table column ({0.2, 1e-17, -0.05},
/// "m", ", ") -> "200, 0, -50 mm"; beyond the plain-decimal range each value is written as
/// formatSignificant writes it. NaN values are written "n/a". An empty list gives "".
std::string formatQuantities(std::span<const double> values_si, std::string_view unit,
                             std::string_view separator = " × ", int significant_digits = 3);

/// The quantity a data key names by skinbot's convention that keys carry their unit
/// ("penetration_max_m", "torque_limit_nm", "volume_cm3"): the key without the unit suffix,
/// the unit to write and the factor from the key's unit to it.
struct KeyUnit {
  std::string_view name;  ///< "penetration_max"
  std::string_view unit;  ///< unit for formatQuantity: "m"
  double factor = 1.0;    ///< value in `unit` = factor × value in the key's unit (1e-3 for _mm)
};

/// The unit suffix of `key`, longest match first: _m, _mm (as m), _m2, _cm2, _m3, _cm3,
/// _kg, _kg_m3 (kg/m³), _kgm2 (kg·m²), _s, _ms (as s), _deg (°), _pa, _n, _nm (N·m), _j,
/// _w, _v, _hz, _pct (%). None for other keys and for a key that is only a suffix ("m").
std::optional<KeyUnit> unitFromKey(std::string_view key);

}  // namespace skinbot::report
