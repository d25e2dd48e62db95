#include "report/pdf/template_render.h"

#include <cmath>
#include <map>
#include <mustache.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <vector>

#include "core/error.h"
#include "report/format_quantity.h"

namespace skinbot::report {
namespace mst = kainjow::mustache;
namespace {

constexpr char kMark = '\x1F';  // brackets the template line number appended to each line
constexpr int kDigits = 3;      // significant digits of every float a template shows

std::string numberText(const nlohmann::json& j) {
  if (j.is_number_integer())
    return j.is_number_unsigned() ? std::to_string(j.get<std::uint64_t>())
                                  : std::to_string(j.get<std::int64_t>());
  // Floats to kDigits significant digits, as the quantities with units, so that a figure
  // reads the same in a table (unit in the header) and in the text; never
  // 0.0014240974939359224.
  return formatSignificant(j.get<double>(), kDigits);
}

/// The quantity text of `v` under `key` ("3.90 kg" for weight_kg = 3.9; "281, 190, 114 mm"
/// for an array body_size_m), or "" when the key names no unit or `v` is not a finite
/// number or an array of them.
std::string quantityText(std::string_view key, const nlohmann::json& v) {
  const std::optional<KeyUnit> ku = unitFromKey(key);
  if (!ku) return "";
  std::vector<double> values;
  auto add = [&](const nlohmann::json& x) {
    if (!x.is_number() || !std::isfinite(x.get<double>())) return false;
    values.push_back(ku->factor * x.get<double>());
    return true;
  };
  if (v.is_array()) {
    if (v.empty()) return "";
    for (const auto& x : v)
      if (!add(x)) return "";
  } else if (!add(v)) {
    return "";
  }
  return formatQuantities(values, ku->unit, ", ", kDigits);
}

mst::data toMustache(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::object: {
      mst::data d(mst::data::type::object);
      // Quantity names two keys would give ("weight" from weight_kg and weight_n) are left
      // out: a template names such a quantity by its key with the unit.
      std::map<std::string, int> quantity_names;
      for (auto it = j.begin(); it != j.end(); ++it)
        if (const auto ku = unitFromKey(it.key())) ++quantity_names[std::string(ku->name)];
      for (auto it = j.begin(); it != j.end(); ++it) {
        d.set(it.key(), toMustache(it.value()));
        // "has_<key>" for arrays, so a template can show a table header only once.
        if (it.value().is_array() && !j.contains("has_" + it.key()))
          d.set("has_" + it.key(), mst::data(!it.value().empty()));
        // The quantity with its unit under the key without the unit suffix.
        if (const std::string q = quantityText(it.key(), it.value()); !q.empty()) {
          const std::string name(unitFromKey(it.key())->name);
          if (!j.contains(name) && quantity_names[name] == 1) d.set(name, mst::data(q));
        }
      }
      return d;
    }
    case nlohmann::json::value_t::array: {
      mst::data d(mst::data::type::list);
      for (const auto& v : j) d.push_back(toMustache(v));
      return d;
    }
    case nlohmann::json::value_t::string:
      return mst::data(j.get<std::string>());
    case nlohmann::json::value_t::boolean:
      return mst::data(j.get<bool>());
    case nlohmann::json::value_t::number_float:
      if (!std::isfinite(j.get<double>())) return mst::data(false);
      return mst::data(numberText(j));
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
      return mst::data(numberText(j));
    default:
      return mst::data(false);  // null, binary, discarded
  }
}

/// True when the line holds only section/inverted/closing/comment tags and blanks, which
/// mustache removes entirely ("standalone" lines): such lines get no line marker.
bool isStandaloneTagLine(std::string_view line) {
  static const std::regex kTags(R"(^[ \t]*(\{\{[#^/!][^}]*\}\}[ \t]*)+$)");
  return std::regex_match(line.begin(), line.end(), kTags);
}

/// Template text with "\x1F<line>\x1F" before every line end that is not a standalone tag
/// line and not inside a tag spanning lines.
std::string markLines(std::string_view text) {
  std::string out;
  out.reserve(text.size() + text.size() / 8);
  int line = 1;
  size_t start = 0;
  int open_tags = 0;
  while (start <= text.size()) {
    size_t end = text.find('\n', start);
    const bool last = end == std::string_view::npos;
    if (last) end = text.size();
    std::string_view l = text.substr(start, end - start);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    for (size_t p = 0; (p = l.find("{{", p)) != std::string_view::npos; p += 2) ++open_tags;
    for (size_t p = 0; (p = l.find("}}", p)) != std::string_view::npos; p += 2) --open_tags;
    out.append(l);
    if (open_tags == 0 && !isStandaloneTagLine(l) && !(last && l.empty()))
      out += kMark + std::to_string(line) + kMark;
    open_tags = std::max(open_tags, 0);
    if (last) break;
    out += '\n';
    start = end + 1;
    ++line;
  }
  return out;
}

/// 1-based line of byte `offset` in `text`.
int lineOf(std::string_view text, size_t offset) {
  offset = std::min(offset, text.size());
  int line = 1;
  for (size_t i = 0; i < offset; ++i) line += text[i] == '\n';
  return line;
}

[[noreturn]] void throwTemplateError(std::string_view name, std::string_view marked,
                                     const std::string& message) {
  // kainjow reports "... at <offset>"; turn the offset into a line of the template.
  static const std::regex kAt(R"(^(.*) at ([0-9]+)$)");
  std::smatch m;
  if (std::regex_match(message, m, kAt)) {
    const int line = lineOf(marked, static_cast<size_t>(std::stoull(m[2].str())));
    throwBadInput("template '" + std::string(name) + "' line " + std::to_string(line) + ": " +
                  m[1].str());
  }
  throwBadInput("template '" + std::string(name) + "': " + message);
}

std::string renderWith(std::string_view name, const std::string& text, const mst::data& data) {
  mst::mustache tmpl(text);
  if (!tmpl.is_valid()) throwTemplateError(name, text, tmpl.error_message());
  tmpl.set_custom_escape([](const std::string& s) { return escapeMarkup(s); });
  std::string out = tmpl.render(data);
  if (!tmpl.is_valid()) throwTemplateError(name, text, tmpl.error_message());
  return out;
}

std::vector<MarkupLine> splitPlain(const std::string& s) {
  std::vector<MarkupLine> lines;
  size_t start = 0;
  while (true) {
    const size_t end = s.find('\n', start);
    std::string l = s.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!l.empty() && l.back() == '\r') l.pop_back();
    lines.push_back({l, 0});
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return lines;
}

}  // namespace

std::string escapeMarkup(std::string_view value) {
  std::string out;
  out.reserve(value.size() + 4);
  static constexpr std::string_view kBlockStarts[] = {"# ", "## ", "### ", "- ", "![", "[[", ":::"};
  size_t start = 0;  // each line of a multi-line value is escaped as a value of its own
  while (start <= value.size()) {
    const size_t nl = value.find('\n', start);
    const std::string_view line =
        value.substr(start, nl == std::string_view::npos ? std::string_view::npos : nl - start);
    for (std::string_view s : kBlockStarts)
      if (line.substr(0, s.size()) == s) {
        out += '\\';
        break;
      }
    for (size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (c == kMark) continue;  // never let data forge a line marker
      if (c == '\\' || c == '|' || c == '*' || c == '`') out += '\\';
      if (i == 5 && c == ':' && line.substr(0, 5) == "Table") out += '\\';  // not a caption
      out += c;
    }
    if (nl == std::string_view::npos) break;
    out += '\n';
    start = nl + 1;
  }
  return out;
}

std::vector<MarkupLine> renderTemplateLines(std::string_view template_text,
                                            const nlohmann::json& data,
                                            std::string_view template_name) {
  const mst::data d = toMustache(data);
  const std::string plain_text(template_text);
  const std::string plain = renderWith(template_name, plain_text, d);
  if (plain_text.find("{{=") != std::string::npos) return splitPlain(plain);

  const std::string marked = renderWith(template_name, markLines(template_text), d);
  // Split, read and strip markers; lines without a marker (from data holding newlines)
  // take the marker of the next line.
  std::vector<MarkupLine> lines = splitPlain(marked);
  std::string joined;
  int pending_from = 0;
  for (size_t i = 0; i < lines.size(); ++i) {
    std::string& t = lines[i].text;
    int found = 0;
    std::string clean;
    for (size_t k = 0; k < t.size(); ++k) {
      if (t[k] == kMark) {
        const size_t e = t.find(kMark, k + 1);
        if (e == std::string::npos) break;
        if (!found) found = std::atoi(t.substr(k + 1, e - k - 1).c_str());
        k = e;
        continue;
      }
      clean += t[k];
    }
    t = clean;
    if (found) {
      for (size_t j = static_cast<size_t>(pending_from); j <= i; ++j)
        lines[j].template_line = found;
      pending_from = static_cast<int>(i) + 1;
    }
    if (i) joined += '\n';
    joined += t;
  }
  // The markers must not change what mustache produced; if they did (an unusual template),
  // fall back to the plain rendering without line numbers.
  if (joined != plain) return splitPlain(plain);
  return lines;
}

std::string renderTemplate(std::string_view template_text, const nlohmann::json& data,
                           std::string_view template_name) {
  const std::vector<MarkupLine> lines = renderTemplateLines(template_text, data, template_name);
  std::string out;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (i) out += '\n';
    out += lines[i].text;
  }
  return out;
}

}  // namespace skinbot::report
