// writeDirDiffPage: the HTML triage page of `skinbot imgdiff EXPECTED_DIR ACTUAL_DIR --out DIR`.
#include <cctype>
#include <cmath>
#include <cstdio>
#include <system_error>

#include "core/error.h"
#include "core/text.h"
#include "io/atomic_file.h"
#include "report/imgdiff/imgdiff_command.h"
#include "report/imgdiff/imgdiff_dirs.h"

namespace skinbot::report {
namespace {

namespace fs = std::filesystem;

const char* statusWord(DirEntryStatus s) {
  switch (s) {
    case DirEntryStatus::kPass:
      return "pass";
    case DirEntryStatus::kFail:
      return "DIFFERENT";
    case DirEntryStatus::kMissing:
      return "MISSING";
    case DirEntryStatus::kExtra:
      return "EXTRA";
    case DirEntryStatus::kError:
      return "ERROR";
  }
  return "?";
}

// Relative links: every path segment percent-encoded where it is not a safe character.
std::string urlPath(const std::string& path) {
  std::string out;
  for (const unsigned char c : path) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '_' || c == '.' || c == '~') {
      out += static_cast<char>(c);
    } else {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", c);
      out += buf;
    }
  }
  return out;
}

std::string numbers(const DirEntry& e) {
  const DiffResult& r = e.result;
  if (e.status != DirEntryStatus::kPass && e.status != DirEntryStatus::kFail) return "";
  if (r.size_mismatch)
    return "size " + std::to_string(r.width) + "&times;" + std::to_string(r.height) + " vs " +
           std::to_string(r.actual_width) + "&times;" + std::to_string(r.actual_height);
  if (r.identical) return "identical";
  return std::to_string(r.differing_pixels) + " px (" +
         formatDouble("%.4g", 100 * r.differing_fraction) + " %), " +
         std::to_string(r.blobs.size()) + " blobs, SSIM " + formatDouble("%.5f", r.ssim) +
         ", PSNR " +
         (std::isinf(r.psnr_db) ? std::string("inf") : formatDouble("%.1f", r.psnr_db) + " dB");
}

std::string figure(const std::string& src, const std::string& caption) {
  const std::string s = urlPath(src);
  return "<figure><figcaption>" + caption + "</figcaption><a href=\"" + s + "\"><img src=\"" + s +
         "\" alt=\"" + caption + "\"></a></figure>\n";
}

// The one image of a missing or extra entry, copied as PNG next to the page, in a figure row;
// an image that cannot be read is named instead (the page is still written).
std::string copyShown(const fs::path& src, const fs::path& dst, const std::string& rel,
                      const std::string& caption) {
  Image img;
  try {
    img = readImage(src);
  } catch (const Error& e) {
    return "<p>" + htmlEscape(e.what()) + "</p>\n";
  }
  writePng(dst, img);
  return "<div class=\"row\">\n" + figure(rel, caption) + "</div>\n";
}

}  // namespace

void writeDirDiffPage(const fs::path& out_dir, const DirDiff& diff, const fs::path& expected_dir,
                      const fs::path& actual_dir) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec)
    throwIo("cannot create imgdiff report directory '" + out_dir.string() + "': " + ec.message());
  fs::remove_all(out_dir / "files", ec);
  if (ec) throwIo("cannot clear '" + (out_dir / "files").string() + "': " + ec.message());

  const bool ok = diff.exitCode() == 0;
  std::string h;
  h += htmlPageStart(std::string("imgdiff: ") + (ok ? "all pass" : "differences"));
  h += std::string("<h1 class=\"") +
       (ok ? "ok\">imgdiff: all images pass" : "bad\">imgdiff: differences") + "</h1>\n";
  h += "<p>expected: <code>" + htmlEscape(expected_dir.string()) + "</code><br>actual: <code>" +
       htmlEscape(actual_dir.string()) + "</code></p>\n";
  h += "<p>" + std::to_string(diff.entries.size()) +
       " images: " + std::to_string(diff.count(DirEntryStatus::kPass)) + " pass, " +
       std::to_string(diff.count(DirEntryStatus::kFail)) + " different, " +
       std::to_string(diff.count(DirEntryStatus::kMissing)) + " missing, " +
       std::to_string(diff.count(DirEntryStatus::kExtra)) + " extra, " +
       std::to_string(diff.count(DirEntryStatus::kError)) + " unreadable.</p>\n";
  for (const std::string& n : diff.notes) h += "<p>note: " + htmlEscape(n) + "</p>\n";
  h += "<table>\n<tr><th>image</th><th>verdict</th><th>numbers</th><th>tolerance</th></tr>\n";
  for (size_t i = 0; i < diff.entries.size(); ++i) {
    const DirEntry& e = diff.entries[i];
    const bool pass = e.status == DirEntryStatus::kPass;
    const std::string name = htmlEscape(e.path);
    h += "<tr><td>" + (pass ? name : "<a href=\"#f" + std::to_string(i) + "\">" + name + "</a>") +
         "</td><td class=\"" + (pass ? "ok" : "bad") + "\">" + statusWord(e.status) + "</td><td>" +
         numbers(e) + "</td><td>" +
         (e.tolerance.empty() ? std::string("default")
                              : htmlEscape(e.tolerance) + " (" + kToleranceFileName + ":" +
                                    std::to_string(e.tolerance_line) + ")") +
         "</td></tr>\n";
  }
  h += "</table>\n";

  for (size_t i = 0; i < diff.entries.size(); ++i) {
    const DirEntry& e = diff.entries[i];
    if (e.status == DirEntryStatus::kPass) continue;
    const std::string dir = "files/" + e.path;
    h += "<section id=\"f" + std::to_string(i) + "\">\n<h2 class=\"bad\">" + htmlEscape(e.path) +
         ": " + statusWord(e.status) + "</h2>\n";
    switch (e.status) {
      case DirEntryStatus::kFail: {
        writeDiffArtefacts(out_dir / dir, readImage(expected_dir / e.path),
                           readImage(actual_dir / e.path), e.result,
                           (expected_dir / e.path).string(), (actual_dir / e.path).string());
        h += "<p>" + htmlEscape(e.result.summary()) + "</p>\n";
        if (!e.result.blobs.empty()) {
          h += "<p>blobs (magenta frames in the diff):</p>\n<ul>\n";
          for (size_t b = 0; b < e.result.blobs.size(); ++b)
            h += "<li>" + htmlEscape(e.result.blobText(b)) + "</li>\n";
          h += "</ul>\n";
        }
        h += "<div class=\"row\">\n" + figure(dir + "/expected.png", "expected") +
             figure(dir + "/actual.png", "actual");
        if (!e.result.diff_image.empty())
          h += figure(dir + "/diff.png",
                      "diff (red: differs, yellow: anti-aliasing, magenta: blob)");
        h += "</div>\n";
        break;
      }
      case DirEntryStatus::kMissing:
        h += "<p>The expected image has no counterpart in the actual directory.</p>\n";
        h += copyShown(expected_dir / e.path, out_dir / dir / "expected.png", dir + "/expected.png",
                       "expected");
        break;
      case DirEntryStatus::kExtra:
        h += "<p>No expected image: a new figure, or a renamed one (refresh the goldens with "
             "--update once it is right).</p>\n";
        h += copyShown(actual_dir / e.path, out_dir / dir / "actual.png", dir + "/actual.png",
                       "actual");
        break;
      case DirEntryStatus::kError:
        h += "<p>" + htmlEscape(e.error) + "</p>\n";
        break;
      case DirEntryStatus::kPass:
        break;
    }
    h += "</section>\n";
  }
  h += "</body>\n</html>\n";
  io::writeFileAtomic(out_dir / "index.html", h);
}

}  // namespace skinbot::report
