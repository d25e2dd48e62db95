#include "io/config.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#define TOML_EXCEPTIONS 1
#include <toml++/toml.h>

#include "core/error.h"
#include "io/input_limits.h"

namespace skinbot::io {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json convert(const toml::node& node, const std::string& path, std::map<std::string, int>& lines) {
  if (node.source().begin.line > 0) lines[path] = static_cast<int>(node.source().begin.line);
  if (const auto* t = node.as_table()) {
    json out = json::object();
    for (const auto& [k, v] : *t) {
      const std::string sub =
          path.empty() ? std::string(k.str()) : path + "." + std::string(k.str());
      out[std::string(k.str())] = convert(v, sub, lines);
    }
    return out;
  }
  if (const auto* a = node.as_array()) {
    json out = json::array();
    for (size_t i = 0; i < a->size(); ++i)
      out.push_back(convert(*a->get(i), path + "[" + std::to_string(i) + "]", lines));
    return out;
  }
  if (const auto* s = node.as_string()) return s->get();
  if (const auto* i = node.as_integer()) return i->get();
  if (const auto* d = node.as_floating_point()) return d->get();
  if (const auto* b = node.as_boolean()) return b->get();
  std::ostringstream ss;
  if (const auto* d = node.as_date())
    ss << d->get();
  else if (const auto* t = node.as_time())
    ss << t->get();
  else if (const auto* dt = node.as_date_time())
    ss << dt->get();
  return ss.str();  // dates and times: kept as text
}

std::string typeName(const json& j) {
  if (j.is_number_integer()) return "an integer";
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string \"" + j.get<std::string>() + "\"";
  if (j.is_boolean()) return "a boolean";
  if (j.is_array()) return "an array";
  if (j.is_object()) return "a table";
  return "nothing";
}

std::string fmt(double x) {
  std::ostringstream ss;
  ss << x;
  return ss.str();
}

/// Guard in front of toml++ 3.3 (Debian 12): its is_non_ascii_horizontal_whitespace reaches
/// TOML_UNREACHABLE (undefined behaviour) for most non-ASCII characters where whitespace may
/// stand, e.g. `a = 1°` (found by tests/fuzz/fuzz_robot; reproducer in
/// tests/io/fuzz_regressions/robot/toml_non_ascii_after_value.toml). TOML allows non-ASCII
/// text only inside strings and comments, so anything else is refused here, naming the line.
void checkNonAsciiOnlyInStringsAndComments(const std::string& t, const fs::path& name) {
  size_t line = 1, col = 1;
  size_t i = 0;
  const auto advance = [&](size_t n) {
    for (size_t k = 0; k < n && i < t.size(); ++k, ++i) {
      if (t[i] == '\n') {
        ++line;
        col = 1;
      } else if ((static_cast<unsigned char>(t[i]) & 0xC0) != 0x80) {
        ++col;  // count characters, not UTF-8 continuation bytes
      }
    }
  };
  // A quote opens a string only where TOML has one: a value (after '=', '[', ',', '{') or a
  // key (at the start of a line, after '.', '[', '{' or ','). Elsewhere (`a = 33"x°"`) it is
  // an ordinary character, so the text after it is checked too (toml++ reads on past it).
  char prev = '\n';  // the last character outside strings and comments other than space/tab
  while (i < t.size()) {
    const char c = t[i];
    const bool string_start =
        (c == '"' || c == '\'') && prev != '\0' && std::strchr("\n=[,{.", prev) != nullptr;
    if (c != ' ' && c != '\t' && c != '#') prev = c;
    if (c == '#') {
      while (i < t.size() && t[i] != '\n') advance(1);
    } else if (string_start) {
      const bool multi = t.compare(i, 3, std::string(3, c)) == 0;
      const size_t open = multi ? 3 : 1;
      advance(open);
      while (i < t.size()) {
        if (c == '"' && t[i] == '\\') {
          advance(2);
        } else if (multi ? t.compare(i, 3, std::string(3, c)) == 0 : t[i] == c) {
          advance(open);
          // A multi-line string may end with up to two more quotes ("""a"""").
          while (multi && i < t.size() && t[i] == c) advance(1);
          break;
        } else if (!multi && t[i] == '\n') {
          break;  // unterminated: toml++ reports it
        } else {
          advance(1);
        }
      }
    } else if (static_cast<unsigned char>(c) >= 0x80) {
      throwBadInput(name.string() + ":" + std::to_string(line) + ":" + std::to_string(col) +
                    ": TOML syntax error: a non-ASCII character outside a string or comment "
                    "(quote the value or key)");
    } else {
      advance(1);
    }
  }
}

}  // namespace

ConfigDoc parseToml(const std::string& text, const fs::path& name) {
  ConfigDoc doc;
  doc.file = name;
  checkNonAsciiOnlyInStringsAndComments(text, name);
  try {
    toml::table t = toml::parse(text, name.string());
    doc.root = std::make_shared<json>(convert(t, "", doc.lines));
  } catch (const toml::parse_error& e) {
    std::ostringstream ss;
    ss << name.string() << ":" << e.source().begin.line << ":" << e.source().begin.column
       << ": TOML syntax error: " << e.description();
    throwBadInput(ss.str());
  }
  return doc;
}

ConfigDoc loadToml(const fs::path& file) {
  if (!fs::exists(file)) throwBadInput("config file '" + file.string() + "' does not exist");
  std::error_code ec;
  const auto size = fs::file_size(file, ec);
  if (!ec) checkLimit(kMaxConfigBytes, size, "config file '" + file.string() + "'");
  std::ifstream in(file);
  if (!in) throwIo("cannot read config file '" + file.string() + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseToml(ss.str(), file);
}

ConfigSection::ConfigSection(const ConfigDoc& doc) : ConfigSection(doc, "", doc.root.get()) {}

ConfigSection::ConfigSection(const ConfigDoc& doc, std::string path, const json* node)
    : doc_(&doc),
      path_(std::move(path)),
      node_(node),
      used_(std::make_shared<std::set<std::string>>()) {}

ConfigSection::~ConfigSection() = default;

std::string ConfigSection::keyPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

std::string ConfigSection::where(const std::string& key) const {
  std::string s = doc_->file.string();
  auto it = doc_->lines.find(keyPath(key));
  if (it == doc_->lines.end()) it = doc_->lines.find(path_);
  if (it != doc_->lines.end()) s += ":" + std::to_string(it->second);
  return s + ": key '" + keyPath(key) + "'";
}

void ConfigSection::fail(const std::string& key, const std::string& what) const {
  throwBadInput(where(key) + ": " + what);
}

bool ConfigSection::has(const std::string& key) const {
  return node_ && node_->is_object() && node_->contains(key);
}

const json& ConfigSection::require(const std::string& key) const {
  used_->insert(key);
  if (!has(key)) fail(key, "missing (required)");
  return (*node_)[key];
}

double ConfigSection::number(const std::string& key, double lo, double hi) const {
  const json& j = require(key);
  if (!j.is_number()) fail(key, "expected a number, got " + typeName(j));
  const double x = j.get<double>();
  if (!std::isfinite(x) || x < lo || x > hi)
    fail(key, "value " + fmt(x) + " is out of range [" + fmt(lo) + ", " + fmt(hi) + "]");
  return x;
}

double ConfigSection::number(const std::string& key, double lo, double hi, double fallback) const {
  used_->insert(key);
  return has(key) ? number(key, lo, hi) : fallback;
}

int ConfigSection::integer(const std::string& key, int lo, int hi) const {
  const json& j = require(key);
  if (!j.is_number_integer()) fail(key, "expected an integer, got " + typeName(j));
  const long long x = j.get<long long>();
  if (x < lo || x > hi)
    fail(key, "value " + std::to_string(x) + " is out of range [" + std::to_string(lo) + ", " +
                  std::to_string(hi) + "]");
  return static_cast<int>(x);
}

int ConfigSection::integer(const std::string& key, int lo, int hi, int fallback) const {
  used_->insert(key);
  return has(key) ? integer(key, lo, hi) : fallback;
}

bool ConfigSection::boolean(const std::string& key) const {
  const json& j = require(key);
  if (!j.is_boolean()) fail(key, "expected true or false, got " + typeName(j));
  return j.get<bool>();
}

bool ConfigSection::boolean(const std::string& key, bool fallback) const {
  used_->insert(key);
  return has(key) ? boolean(key) : fallback;
}

std::string ConfigSection::string(const std::string& key) const {
  const json& j = require(key);
  if (!j.is_string()) fail(key, "expected a string, got " + typeName(j));
  return j.get<std::string>();
}

std::string ConfigSection::string(const std::string& key, const std::string& fallback) const {
  used_->insert(key);
  return has(key) ? string(key) : fallback;
}

std::string ConfigSection::choice(const std::string& key, const std::vector<std::string>& allowed,
                                  std::optional<std::string> fallback) const {
  used_->insert(key);
  if (!has(key) && fallback) return *fallback;
  const std::string s = string(key);
  for (const auto& a : allowed)
    if (a == s) return s;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + std::string("\"") + a + "\"";
  fail(key, "\"" + s + "\" is not one of " + list);
}

std::vector<double> ConfigSection::numbers(const std::string& key, double lo, double hi) const {
  const json& j = require(key);
  if (!j.is_array()) fail(key, "expected an array of numbers, got " + typeName(j));
  std::vector<double> out;
  for (size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number())
      fail(key, "element " + std::to_string(i) + ": expected a number, got " + typeName(j[i]));
    const double x = j[i].get<double>();
    if (!std::isfinite(x) || x < lo || x > hi)
      fail(key, "element " + std::to_string(i) + ": value " + fmt(x) + " is out of range [" +
                    fmt(lo) + ", " + fmt(hi) + "]");
    out.push_back(x);
  }
  return out;
}

std::vector<std::string> ConfigSection::strings(const std::string& key) const {
  const json& j = require(key);
  if (!j.is_array()) fail(key, "expected an array of strings, got " + typeName(j));
  std::vector<std::string> out;
  for (size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_string())
      fail(key, "element " + std::to_string(i) + ": expected a string, got " + typeName(j[i]));
    out.push_back(j[i].get<std::string>());
  }
  return out;
}

Vec3 ConfigSection::vec3(const std::string& key, double lo, double hi) const {
  const auto v = numbers(key, lo, hi);
  if (v.size() != 3) fail(key, "expected 3 numbers [x, y, z], got " + std::to_string(v.size()));
  return Vec3(v[0], v[1], v[2]);
}

Vec3 ConfigSection::vec3(const std::string& key, double lo, double hi, const Vec3& fallback) const {
  used_->insert(key);
  return has(key) ? vec3(key, lo, hi) : fallback;
}

fs::path ConfigSection::file(const std::string& key, bool must_exist) const {
  const fs::path rel = string(key);
  const fs::path p = rel.is_absolute() ? rel : doc_->file.parent_path() / rel;
  if (must_exist && !fs::exists(p)) fail(key, "file '" + p.string() + "' does not exist");
  return p;
}

ConfigSection ConfigSection::section(const std::string& key, bool optional) const {
  used_->insert(key);
  if (!has(key)) {
    if (optional) return ConfigSection(*doc_, keyPath(key), nullptr);
    fail(key, "missing table [" + keyPath(key) + "]");
  }
  const json& j = (*node_)[key];
  if (!j.is_object()) fail(key, "expected a table, got " + typeName(j));
  return ConfigSection(*doc_, keyPath(key), &j);
}

std::vector<ConfigSection> ConfigSection::tables(const std::string& key, bool optional) const {
  used_->insert(key);
  std::vector<ConfigSection> out;
  if (!has(key)) {
    if (optional) return out;
    fail(key, "missing array of tables [[" + keyPath(key) + "]]");
  }
  const json& j = (*node_)[key];
  if (!j.is_array())
    fail(key, "expected an array of tables [[" + keyPath(key) + "]], got " + typeName(j));
  for (size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_object()) fail(key, "element " + std::to_string(i) + " is not a table");
    out.emplace_back(*doc_, keyPath(key) + "[" + std::to_string(i) + "]", &j[i]);
  }
  return out;
}

void ConfigSection::finish() const {
  if (!node_ || !node_->is_object()) return;
  for (auto it = node_->begin(); it != node_->end(); ++it) {
    if (used_->count(it.key())) continue;
    std::string allowed;
    for (const auto& k : *used_) allowed += (allowed.empty() ? "" : ", ") + k;
    fail(it.key(),
         "unknown key (allowed here: " + (allowed.empty() ? std::string("none") : allowed) + ")");
  }
}

}  // namespace skinbot::io
