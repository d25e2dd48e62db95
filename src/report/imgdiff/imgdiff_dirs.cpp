#include "report/imgdiff/imgdiff_dirs.h"

#include <algorithm>
#include <cctype>
#include <set>
#include <system_error>

#include "core/error.h"
#include "io/atomic_file.h"
#include "report/imgdiff/parse_tolerance.h"

namespace skinbot::report {
namespace {

namespace fs = std::filesystem;

bool isImageFile(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg";
}

void requireDir(const fs::path& dir, const char* role) {
  std::error_code ec;
  if (!fs::exists(dir, ec))
    throwBadInput(std::string(role) + " directory '" + dir.string() + "' does not exist");
  if (!fs::is_directory(dir, ec))
    throwBadInput(std::string(role) + " '" + dir.string() +
                  "' is not a directory (give two directories or two image files)");
}

// Glob matching over '/'-separated paths: '?' one character but '/', '*' any run without '/',
// "**" any run including '/' ("**/" also matches nothing, so "**/x.png" matches "x.png").
bool match(const char* p, const char* s) {
  if (*p == '\0') return *s == '\0';
  if (p[0] == '*' && p[1] == '*') {
    const char* rest = p + 2;
    if (*rest == '/' && match(rest + 1, s)) return true;
    for (const char* t = s;; ++t) {
      if (match(rest, t)) return true;
      if (*t == '\0') return false;
    }
  }
  if (*p == '*') {
    for (const char* t = s;; ++t) {
      if (match(p + 1, t)) return true;
      if (*t == '\0' || *t == '/') return false;
    }
  }
  if (*s == '\0') return false;
  if (*p == '?') return *s != '/' && match(p + 1, s + 1);
  return *p == *s && match(p + 1, s + 1);
}

std::string trimmed(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

}  // namespace

bool globMatch(const std::string& pattern, const std::string& path) {
  return match(pattern.c_str(), path.c_str());
}

std::vector<ToleranceRule> parseToleranceRules(const std::string& text,
                                               const std::string& file_label,
                                               const DiffOptions& base) {
  std::vector<ToleranceRule> rules;
  size_t pos = 0;
  for (int line = 1; pos <= text.size(); ++line) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string l = trimmed(text.substr(pos, end - pos));
    pos = end + 1;
    if (l.empty() || l[0] == '#') continue;
    const std::string where = file_label + ":" + std::to_string(line) + ": ";
    const size_t gap = l.find_first_of(" \t");
    if (gap == std::string::npos)
      throwBadInput(where + "\"" + l +
                    "\" has no tolerance: expected \"PATTERN TOLERANCE\", e.g. "
                    "\"plots/*.png px:0.5%,blob:5\"");
    ToleranceRule r;
    r.pattern = l.substr(0, gap);
    r.spec = trimmed(l.substr(gap));
    r.line = line;
    if (r.pattern.front() == '/' || r.pattern.find('\\') != std::string::npos)
      throwBadInput(where + "pattern \"" + r.pattern +
                    "\" must be a path relative to the expected directory with '/' separators");
    try {
      r.options = parseTolerance(r.spec, base);
    } catch (const Error& e) {
      throwBadInput(where + e.what());
    }
    rules.push_back(std::move(r));
  }
  return rules;
}

int DirDiff::exitCode() const {
  if (count(DirEntryStatus::kError) > 0) return 2;
  return entries.size() == count(DirEntryStatus::kPass) ? 0 : 1;
}

size_t DirDiff::count(DirEntryStatus s) const {
  return static_cast<size_t>(std::count_if(entries.begin(), entries.end(),
                                           [s](const DirEntry& e) { return e.status == s; }));
}

std::vector<std::string> listImages(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_regular_file(ec) || !isImageFile(it->path())) continue;
    out.push_back(fs::relative(it->path(), dir, ec).generic_string());
  }
  if (ec) throwIo("cannot list the images under '" + dir.string() + "': " + ec.message());
  std::sort(out.begin(), out.end());
  return out;
}

DirDiff compareImageDirs(const fs::path& expected_dir, const fs::path& actual_dir,
                         const DiffOptions& base) {
  requireDir(expected_dir, "expected");
  requireDir(actual_dir, "actual");
  std::vector<ToleranceRule> rules;
  const fs::path tol_file = expected_dir / kToleranceFileName;
  std::error_code ec;
  if (fs::exists(tol_file, ec))
    rules = parseToleranceRules(io::readFile(tol_file), tol_file.string(), base);

  const std::vector<std::string> expected = listImages(expected_dir);
  const std::vector<std::string> actual = listImages(actual_dir);
  std::set<std::string> all(expected.begin(), expected.end());
  all.insert(actual.begin(), actual.end());
  const std::set<std::string> in_expected(expected.begin(), expected.end()),
      in_actual(actual.begin(), actual.end());

  DirDiff d;
  std::vector<bool> rule_used(rules.size(), false);
  for (const std::string& path : all) {
    DirEntry e;
    e.path = path;
    DiffOptions options = base;
    for (size_t i = rules.size(); i-- > 0;)  // the last matching rule wins
      if (globMatch(rules[i].pattern, path)) {
        options = rules[i].options;
        e.tolerance = rules[i].spec;
        e.tolerance_line = rules[i].line;
        rule_used[i] = true;
        break;
      }
    if (!in_actual.count(path)) {
      e.status = DirEntryStatus::kMissing;
    } else if (!in_expected.count(path)) {
      e.status = DirEntryStatus::kExtra;
    } else {
      try {
        e.result =
            compareImages(readImage(expected_dir / path), readImage(actual_dir / path), options);
        e.status = e.result.within_tolerance ? DirEntryStatus::kPass : DirEntryStatus::kFail;
      } catch (const std::exception& ex) {  // Error(kIo) or an OpenCV exception
        e.status = DirEntryStatus::kError;
        e.error = ex.what();
      }
    }
    d.entries.push_back(std::move(e));
  }
  for (size_t i = 0; i < rules.size(); ++i)
    if (!rule_used[i])
      d.notes.push_back(tol_file.string() + ":" + std::to_string(rules[i].line) + ": pattern \"" +
                        rules[i].pattern + "\" matches no image");
  return d;
}

namespace {

std::string countsLine(const DirDiff& d) {
  size_t identical = 0;
  for (const DirEntry& e : d.entries)
    identical += e.status == DirEntryStatus::kPass && e.result.identical;
  return std::to_string(d.entries.size()) +
         " images: " + std::to_string(d.count(DirEntryStatus::kPass)) + " pass (" +
         std::to_string(identical) + " identical), " +
         std::to_string(d.count(DirEntryStatus::kFail)) + " different, " +
         std::to_string(d.count(DirEntryStatus::kMissing)) + " missing, " +
         std::to_string(d.count(DirEntryStatus::kExtra)) + " extra, " +
         std::to_string(d.count(DirEntryStatus::kError)) + " unreadable";
}

int update(const fs::path& expected_dir, const fs::path& actual_dir, std::ostream& out) {
  requireDir(actual_dir, "actual");
  std::error_code ec;
  if (!fs::exists(expected_dir, ec)) fs::create_directories(expected_dir, ec);
  requireDir(expected_dir, "expected");
  const std::vector<std::string> expected = listImages(expected_dir);
  const std::set<std::string> in_expected(expected.begin(), expected.end());
  const std::vector<std::string> actual = listImages(actual_dir);
  const std::set<std::string> in_actual(actual.begin(), actual.end());
  size_t written = 0, unchanged = 0;
  for (const std::string& path : actual) {
    const fs::path src = actual_dir / path, dst = expected_dir / path;
    const Image fresh = readImage(src);  // an unreadable new image is an error, never a golden
    if (in_expected.count(path)) {
      bool same = false;
      try {
        same = compareImages(readImage(dst), fresh).identical;
      } catch (const Error&) {  // an unreadable golden is replaced
      }
      if (same) {
        ++unchanged;
        continue;
      }
    }
    io::writeFileAtomic(dst, io::readFile(src));
    out << "imgdiff: updated " << path << (in_expected.count(path) ? "" : " (new)") << "\n";
    ++written;
  }
  for (const std::string& path : expected)
    if (!in_actual.count(path))
      out << "imgdiff: kept " << path
          << ", not produced by ACTUAL (delete it by hand if intended)\n";
  out << "imgdiff: update: " << written << " written, " << unchanged << " unchanged\n";
  return 0;
}

}  // namespace

int runImgdiffDirs(const fs::path& expected_dir, const fs::path& actual_dir,
                   const DiffOptions& base, const std::optional<fs::path>& out_dir,
                   bool update_goldens, std::ostream& out) {
  try {
    if (update_goldens) return update(expected_dir, actual_dir, out);
    const DirDiff d = compareImageDirs(expected_dir, actual_dir, base);
    for (const DirEntry& e : d.entries) {
      switch (e.status) {
        case DirEntryStatus::kPass:
          break;
        case DirEntryStatus::kFail:
          out << "imgdiff: " << e.path << ": " << e.result.summary() << "\n";
          break;
        case DirEntryStatus::kMissing:
          out << "imgdiff: " << e.path << ": missing in ACTUAL (" << actual_dir.string() << ")\n";
          break;
        case DirEntryStatus::kExtra:
          out << "imgdiff: " << e.path << ": extra: no expected image in " << expected_dir.string()
              << "\n";
          break;
        case DirEntryStatus::kError:
          out << "imgdiff: " << e.path << ": error: " << e.error << "\n";
          break;
      }
    }
    for (const std::string& n : d.notes) out << "imgdiff: note: " << n << "\n";
    out << "imgdiff: " << countsLine(d) << "\n";
    if (out_dir) {
      writeDirDiffPage(*out_dir, d, expected_dir, actual_dir);
      out << "imgdiff: report " << (*out_dir / "index.html").string() << "\n";
    }
    return d.exitCode();
  } catch (const std::exception& e) {
    out << "imgdiff: error: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace skinbot::report
