#pragma once
/// The `imgdiff` action: compare two image files, print a one-line verdict and write a
/// browsable diff report. The CLI only parses arguments and calls runImgdiff.
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>

#include "report/imgdiff/image_diff.h"
#include "report/imgdiff/parse_tolerance.h"

namespace skinbot::report {

/// When runImgdiff writes its artefacts into out_dir.
enum class ArtefactPolicy {
  kOnFailure,  ///< only when the images are not within tolerance (default)
  kAlways,     ///< after every successful comparison
};

/// `s` with & < > " ' replaced by HTML character references (for text and attribute values).
std::string htmlEscape(const std::string& s);

/// The start of an imgdiff HTML page (doctype, title, the shared stylesheet, <body>), for the
/// single-image report and the directory triage page.
std::string htmlPageStart(const std::string& title);

/// Writes the diff report into `out_dir` (created if needed), each file atomically:
///   expected.png, actual.png  the inputs as 8-bit RGB PNG,
///   diff.png                  result.diff_image (skipped when empty, i.e. size mismatch),
///   index.html                self-contained page (inline CSS, no scripts) showing the
///                             three images side by side via relative links, with the
///                             verdict and metrics; `expected_label` / `actual_label`
///                             (e.g. the source paths) are shown HTML-escaped.
/// Output is deterministic (no timestamps). Throws Error(kIo) naming the file on failure.
void writeDiffArtefacts(const std::filesystem::path& out_dir, const Image& expected,
                        const Image& actual, const DiffResult& result,
                        const std::string& expected_label, const std::string& actual_label);

/// Compares image files `expected` and `actual` (PNG, JPEG or anything OpenCV reads)
/// with `options` and prints one line to `out`:
///   "imgdiff: identical" | "imgdiff: within tolerance (N px = X%, SSIM=...)" |
///   "imgdiff: DIFFERENT (...)" | "imgdiff: error: <message naming the file>".
/// When `out_dir` is given, writeDiffArtefacts fills it if the images are not within
/// tolerance, or always under ArtefactPolicy::kAlways; the line "imgdiff: report <path>"
/// then follows.
/// Returns the exit code: 0 within tolerance (identical included), 1 not within
/// tolerance (size mismatch included), 2 on error (missing or unreadable input, invalid
/// options, artefacts that cannot be written). Does not throw skinbot::Error.
int runImgdiff(const std::filesystem::path& expected, const std::filesystem::path& actual,
               const DiffOptions& options, const std::optional<std::filesystem::path>& out_dir,
               std::ostream& out, ArtefactPolicy policy = ArtefactPolicy::kOnFailure);

}  // namespace skinbot::report
