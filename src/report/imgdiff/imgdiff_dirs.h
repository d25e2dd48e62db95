#pragma once
/// `skinbot imgdiff EXPECTED_DIR ACTUAL_DIR`: compare every image of two directory trees (a
/// golden run directory and a new one), matched by relative path, with per-file tolerances,
/// and write one HTML triage page.
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "report/imgdiff/image_diff.h"

namespace skinbot::report {

/// Name of the optional per-file tolerance file at the top of the expected directory.
inline constexpr const char* kToleranceFileName = "imgdiff_tolerance.txt";

/// One rule of the tolerance file: images whose relative path matches `pattern` use
/// `options` (parseTolerance(spec) on top of the command's tolerance).
struct ToleranceRule {
  std::string pattern;  ///< glob over the '/'-separated relative path: '*' and '?' stay
                        ///< within one segment, "**" matches across segments
  std::string spec;     ///< the tolerance string as written
  DiffOptions options;  ///< the parsed tolerance
  int line = 0;         ///< 1-based line in the file
};

/// Parses the tolerance file's text: one rule per line, "PATTERN TOLERANCE" (separated by
/// blanks; TOLERANCE is the rest of the line in parseTolerance syntax, applied on top of
/// `base`), '#' starts a comment line, blank lines are ignored. Throws Error(kBadInput)
/// naming `file_label`, the line and what was expected for a line without a tolerance, an
/// absolute pattern or a bad tolerance.
std::vector<ToleranceRule> parseToleranceRules(const std::string& text,
                                               const std::string& file_label,
                                               const DiffOptions& base);

/// True when the relative path `path` ('/' separators) matches the glob `pattern`.
bool globMatch(const std::string& pattern, const std::string& path);

/// Verdict for one relative path.
enum class DirEntryStatus {
  kPass,     ///< within tolerance (identical included)
  kFail,     ///< not within tolerance (size mismatch included)
  kMissing,  ///< in the expected tree only: the new run did not produce it
  kExtra,    ///< in the actual tree only: no golden for it
  kError,    ///< one of the two files cannot be read as an image
};

struct DirEntry {
  std::string path;  ///< relative path, '/' separators
  DirEntryStatus status = DirEntryStatus::kPass;
  DiffResult result;       ///< for kPass and kFail
  std::string tolerance;   ///< the rule's tolerance string, or "" (default)
  int tolerance_line = 0;  ///< line of the rule in the tolerance file, 0 for the default
  std::string error;       ///< for kError
};

struct DirDiff {
  std::vector<DirEntry> entries;   ///< sorted by path
  std::vector<std::string> notes;  ///< e.g. tolerance rules that matched no image
  /// 0 all pass, 1 a failure, missing or extra image, 2 an unreadable image.
  [[nodiscard]] int exitCode() const;
  [[nodiscard]] size_t count(DirEntryStatus s) const;
};

/// Image files (extensions .png, .jpg, .jpeg, any case) under `dir`, as sorted relative paths
/// with '/' separators; the tolerance file is not an image. Throws Error(kIo) for a directory
/// that cannot be read.
std::vector<std::string> listImages(const std::filesystem::path& dir);

/// Compares the two trees (both must be existing directories: Error(kBadInput) otherwise),
/// each image with the last rule of EXPECTED/imgdiff_tolerance.txt that matches its path, else
/// with `base`.
DirDiff compareImageDirs(const std::filesystem::path& expected_dir,
                         const std::filesystem::path& actual_dir, const DiffOptions& base);

/// Writes `out_dir`/index.html (self-contained, no scripts: a table of every image with its
/// verdict and numbers, then expected / actual / diff of every failing, missing or extra image)
/// and the images it shows under `out_dir`/files/<relative path>/ (expected.png, actual.png,
/// diff.png, and writeDiffArtefacts' own index.html). An earlier `out_dir`/files is removed
/// first. Throws Error(kIo) naming the file on failure.
void writeDirDiffPage(const std::filesystem::path& out_dir, const DirDiff& diff,
                      const std::filesystem::path& expected_dir,
                      const std::filesystem::path& actual_dir);

/// The directory mode of `skinbot imgdiff`. Prints one line per image that does not pass
/// ("imgdiff: <path>: DIFFERENT (...)" / "missing in ACTUAL" / "extra: no expected image" /
/// "error: ..."), the notes, then "imgdiff: N images: ..." with the counts and, with
/// `out_dir`, "imgdiff: report <out_dir>/index.html" (the page is written on every run).
/// Returns 0 / 1 / 2 as DirDiff::exitCode, 2 also for a missing directory or a bad tolerance
/// file (printed as "imgdiff: error: ..."). Does not throw skinbot::Error.
///
/// With `update`, nothing is compared: every image of ACTUAL whose pixels differ from its
/// golden (or that has none) is copied into EXPECTED, one line "imgdiff: updated <path>" each;
/// goldens that ACTUAL lacks are listed ("kept, not produced by ACTUAL") but not deleted; an
/// unreadable golden is replaced. Returns 0, or 2 on an error (an image of ACTUAL that cannot
/// be read stops the update there, before it is copied).
int runImgdiffDirs(const std::filesystem::path& expected_dir,
                   const std::filesystem::path& actual_dir, const DiffOptions& base,
                   const std::optional<std::filesystem::path>& out_dir, bool update,
                   std::ostream& out);

}  // namespace skinbot::report
