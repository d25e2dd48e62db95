#include "report/imgdiff/parse_tolerance.h"

#include <charconv>
#include <cmath>
#include <set>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace skinbot::report {
namespace {

constexpr const char* kSyntax =
    "expected a fraction like \"0.001\", a percentage like \"0.5%\", or comma-separated "
    "items from px:<fraction|percent>, ssim:<-1..1|off>, threshold:<0..1>, aa:<on|off>, "
    "blob:<odd erosion size 1..99|off>";

std::string_view trim(std::string_view s) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// "text" with double quotes, built by appending (sidesteps a GCC 12 -Wrestrict false positive
// on `"\"" + std::string(...)`).
std::string inQuotes(std::string_view text) {
  std::string q;
  q.reserve(text.size() + 2);
  q.push_back('"');
  q.append(text);
  q.push_back('"');
  return q;
}

[[noreturn]] void fail(const std::string& spec, std::string_view item, const std::string& why) {
  throwBadInput("tolerance " + inQuotes(spec) + ": item " + inQuotes(item) + ": " + why + " (" +
                kSyntax + ")");
}

// Parses the whole of `text` as a finite decimal number ("0.01", "+1", "1e-3").
bool parseNumber(std::string_view text, double& value) {
  // from_chars rejects a leading '+'; accept one before a digit or '.' only.
  if (text.size() > 1 && text.front() == '+' && text[1] != '+' && text[1] != '-')
    text.remove_prefix(1);
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end && std::isfinite(value);
}

// `text` as a number in [lo, hi]; `what` and `range` ("[0, 1]") name it in errors.
double parseRanged(const std::string& spec, std::string_view item, std::string_view text, double lo,
                   double hi, const char* what, const char* range) {
  double v = 0;
  if (!parseNumber(text, v)) fail(spec, item, inQuotes(text) + " is not a number");
  if (v < lo || v > hi)
    fail(spec, item, std::string(what) + " " + std::string(text) + " is outside " + range);
  return v;
}

// "0.001" or "0.1%" -> fraction in [0, 1].
double parseFraction(const std::string& spec, std::string_view item, std::string_view text) {
  text = trim(text);
  if (!text.empty() && text.back() == '%') {
    const std::string_view number = trim(text.substr(0, text.size() - 1));
    double pct = 0;
    if (!parseNumber(number, pct)) fail(spec, item, inQuotes(number) + " is not a number");
    if (pct < 0 || pct > 100)
      fail(spec, item, "percentage " + std::string(number) + " is outside [0, 100]");
    return pct / 100.0;
  }
  return parseRanged(spec, item, text, 0.0, 1.0, "pixel fraction", "[0, 1]");
}

bool parseSwitch(const std::string& spec, std::string_view item, std::string_view text) {
  if (text == "on" || text == "1" || text == "true") return true;
  if (text == "off" || text == "0" || text == "false") return false;
  fail(spec, item, inQuotes(text) + " is not on/off");
}

}  // namespace

DiffOptions parseTolerance(const std::string& spec, const DiffOptions& base) {
  DiffOptions o = base;
  const std::string_view all = trim(spec);
  if (all.empty()) fail(spec, all, "empty tolerance");
  if (all.find(':') == std::string_view::npos && all.find(',') == std::string_view::npos) {
    o.max_diff_fraction = parseFraction(spec, all, all);
    return o;
  }
  std::set<std::string, std::less<>> seen;
  size_t start = 0;
  while (true) {
    const size_t comma = all.find(',', start);
    const std::string_view item = trim(all.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (item.empty()) fail(spec, item, "empty item (stray comma?)");
    const size_t colon = item.find(':');
    if (colon == std::string_view::npos) fail(spec, item, "missing \"key:\"");
    const std::string_view key = trim(item.substr(0, colon));
    const std::string_view value = trim(item.substr(colon + 1));
    if (!seen.insert(std::string(key)).second)
      fail(spec, item, "key " + inQuotes(key) + " given twice");
    if (key == "px") {
      o.max_diff_fraction = parseFraction(spec, item, value);
    } else if (key == "ssim") {
      o.min_ssim =
          value == "off" ? -1.0 : parseRanged(spec, item, value, -1.0, 1.0, "SSIM", "[-1, 1]");
    } else if (key == "threshold") {
      o.threshold = parseRanged(spec, item, value, 0.0, 1.0, "threshold", "[0, 1]");
    } else if (key == "blob") {
      if (value == "off") {
        o.blob_erosion = 0;
      } else {
        const double k = parseRanged(spec, item, value, 1.0, 99.0, "blob erosion", "[1, 99]");
        if (k != std::floor(k) || static_cast<int>(k) % 2 == 0)
          fail(spec, item, "blob erosion " + std::string(value) + " is not an odd whole number");
        o.blob_erosion = static_cast<int>(k);
      }
    } else if (key == "aa") {
      o.detect_antialiasing = parseSwitch(spec, item, value);
    } else {
      fail(spec, item, "unknown key " + inQuotes(key));
    }
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return o;
}

}  // namespace skinbot::report
