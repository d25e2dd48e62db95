#pragma once
/// Validated reading of TOML configuration files (robots, scenarios, shapes).
///
/// A ConfigSection tracks which keys were read; finish() rejects any key that was not,
/// naming it and listing the keys that are allowed. Every getter names the file, the
/// line and the full key path when a value is missing, of the wrong type or out of range.
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/types.h"

namespace skinbot::io {

/// A parsed TOML document (held as JSON values) with the source line of every key.
struct ConfigDoc {
  std::filesystem::path file;
  std::shared_ptr<const nlohmann::json> root;
  std::map<std::string, int> lines;  ///< dotted key path ("a.b[2].c") -> 1-based line
};

/// Parses a TOML file. Throws Error(kBadInput) "<file>:<line>:<col>: <reason>" on syntax
/// errors and Error(kBadInput) naming the file when it does not exist.
ConfigDoc loadToml(const std::filesystem::path& file);
/// Parses TOML text; `name` is used in messages in place of a file name.
ConfigDoc parseToml(const std::string& text, const std::filesystem::path& name);

/// A table inside a ConfigDoc.
class ConfigSection {
 public:
  /// The document's root table.
  explicit ConfigSection(const ConfigDoc& doc);
  ConfigSection(const ConfigDoc& doc, std::string path, const nlohmann::json* node);
  ConfigSection(const ConfigSection&) = default;
  ~ConfigSection();

  [[nodiscard]] bool has(const std::string& key) const;
  /// A number within [lo, hi] (inclusive). Integers are accepted for numbers.
  double number(const std::string& key, double lo, double hi) const;
  double number(const std::string& key, double lo, double hi, double fallback) const;
  int integer(const std::string& key, int lo, int hi) const;
  int integer(const std::string& key, int lo, int hi, int fallback) const;
  bool boolean(const std::string& key) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string string(const std::string& key) const;
  std::string string(const std::string& key, const std::string& fallback) const;
  /// A string that must be one of `allowed`.
  std::string choice(const std::string& key, const std::vector<std::string>& allowed,
                     std::optional<std::string> fallback = std::nullopt) const;
  /// An array of exactly 3 numbers, each within [lo, hi].
  Vec3 vec3(const std::string& key, double lo = -1e9, double hi = 1e9) const;
  Vec3 vec3(const std::string& key, double lo, double hi, const Vec3& fallback) const;
  std::vector<double> numbers(const std::string& key, double lo, double hi) const;
  std::vector<std::string> strings(const std::string& key) const;
  /// A path relative to the document's directory; must exist if `must_exist`.
  std::filesystem::path file(const std::string& key, bool must_exist = true) const;
  /// A sub-table; required unless `optional` (then an empty section is returned).
  ConfigSection section(const std::string& key, bool optional = false) const;
  /// An array of tables ([[key]]); empty when absent and `optional`.
  std::vector<ConfigSection> tables(const std::string& key, bool optional = false) const;

  /// Throws if any key of this table was not read (typo protection).
  void finish() const;
  /// Dotted path of `key` inside this section, e.g. "robot.skin.thickness_m".
  [[nodiscard]] std::string keyPath(const std::string& key) const;
  /// "file:line: key 'path'" prefix for messages about `key`.
  [[nodiscard]] std::string where(const std::string& key) const;
  [[nodiscard]] const ConfigDoc& doc() const { return *doc_; }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

 private:
  const nlohmann::json& require(const std::string& key) const;
  const ConfigDoc* doc_;
  std::string path_;
  const nlohmann::json* node_;
  std::shared_ptr<std::set<std::string>> used_;
};

}  // namespace skinbot::io
