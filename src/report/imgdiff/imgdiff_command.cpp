#include "report/imgdiff/imgdiff_command.h"

#include <cmath>
#include <cstdio>
#include <system_error>

#include "core/error.h"
#include "core/text.h"
#include "io/atomic_file.h"

namespace skinbot::report {
namespace {

namespace fs = std::filesystem;

std::string sizeText(int w, int h) { return std::to_string(w) + " &times; " + std::to_string(h); }

std::string indexHtml(const DiffResult& r, const std::string& expected_label,
                      const std::string& actual_label) {
  const std::string verdict = r.identical          ? "identical"
                              : r.within_tolerance ? "within tolerance"
                                                   : "DIFFERENT";
  const std::string verdict_class = r.within_tolerance ? "ok" : "bad";
  std::string h;
  h += htmlPageStart("imgdiff: " + verdict);
  h += "<h1 class=\"" + verdict_class + "\">imgdiff: " + verdict + "</h1>\n";
  h += "<p>" + htmlEscape(r.summary()) + "</p>\n";
  h += "<table class=\"m\">\n";
  auto row = [&h](const std::string& k, const std::string& v) {
    h += "<tr><th>" + k + "</th><td>" + v + "</td></tr>\n";
  };
  row("expected", htmlEscape(expected_label) + " (" + sizeText(r.width, r.height) + ")");
  row("actual", htmlEscape(actual_label) + " (" + sizeText(r.actual_width, r.actual_height) + ")");
  if (!r.size_mismatch) {
    row("differing pixels", std::to_string(r.differing_pixels) + " (" +
                                formatDouble("%.4g", 100.0 * r.differing_fraction) + " %; limit " +
                                formatDouble("%.4g", 100.0 * r.options.max_diff_fraction) + " %)");
    if (r.options.blob_erosion > 0) {
      const std::string k = std::to_string(r.options.blob_erosion);
      std::string blobs = r.blobs.empty() ? std::string("none") : std::string();
      for (size_t i = 0; i < r.blobs.size(); ++i)
        blobs += (i ? "<br>" : "") + htmlEscape(r.blobText(i));
      row("blobs (survive " + k + "&times;" + k + " erosion)", blobs);
    } else {
      row("blobs", "criterion off");
    }
    row("anti-aliased pixels (ignored)",
        r.options.detect_antialiasing ? std::to_string(r.antialiased_pixels) : "detection off");
    row("SSIM (luma)", formatDouble("%.5f", r.ssim) +
                           (r.options.min_ssim <= -1.0
                                ? std::string(" (criterion off)")
                                : " (minimum " + formatDouble("%.5g", r.options.min_ssim) + ")"));
    row("PSNR",
        std::isinf(r.psnr_db) ? std::string("infinite") : formatDouble("%.2f", r.psnr_db) + " dB");
    row("colour threshold", formatDouble("%.3g", r.options.threshold) + " (YIQ)");
  }
  h += "</table>\n<div class=\"row\">\n";
  auto figure = [&h](const std::string& file, const std::string& caption) {
    h += "<figure><figcaption>" + caption + "</figcaption><a href=\"" + file + "\"><img src=\"" +
         file + "\" alt=\"" + caption + "\"></a></figure>\n";
  };
  figure("expected.png", "expected");
  figure("actual.png", "actual");
  if (!r.diff_image.empty())
    figure("diff.png",
           "diff (red: differs, yellow: anti-aliasing, magenta frame: blob, grey: unchanged)");
  else
    h += "<p>No diff image: the sizes differ.</p>\n";
  h += "</div>\n</body>\n</html>\n";
  return h;
}

}  // namespace

std::string htmlEscape(const std::string& s) { return xmlEscape(s); }

std::string htmlPageStart(const std::string& title) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
         htmlEscape(title) +
         "</title>\n<style>\n"
         "body{font-family:sans-serif;margin:1.5em;color:#222}\n"
         ".ok{color:#197a2b}.bad{color:#b3141b}\n"
         "table{border-collapse:collapse;margin:1em 0}\n"
         "td,th{border:1px solid #ccc;padding:.25em .6em;text-align:left;vertical-align:top}\n"
         ".row{display:flex;gap:1em;flex-wrap:wrap;align-items:flex-start}\n"
         "figure{margin:0}figcaption{font-size:.9em;margin-bottom:.3em;word-break:break-all}\n"
         "img{max-width:31vw;border:1px solid #888;image-rendering:pixelated}\n"
         "section{border-top:2px solid #ddd;margin-top:1.5em;padding-top:.5em}\n"
         "</style>\n</head>\n<body>\n";
}

void writeDiffArtefacts(const fs::path& out_dir, const Image& expected, const Image& actual,
                        const DiffResult& result, const std::string& expected_label,
                        const std::string& actual_label) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec)
    throwIo("cannot create imgdiff report directory '" + out_dir.string() + "': " + ec.message());
  writePng(out_dir / "expected.png", expected);
  writePng(out_dir / "actual.png", actual);
  const fs::path diff = out_dir / "diff.png";
  if (!result.diff_image.empty()) {
    writePng(diff, result.diff_image);
  } else {
    fs::remove(diff, ec);  // a stale diff.png from an earlier run would mislead
  }
  io::writeFileAtomic(out_dir / "index.html", indexHtml(result, expected_label, actual_label));
}

int runImgdiff(const fs::path& expected, const fs::path& actual, const DiffOptions& options,
               const std::optional<fs::path>& out_dir, std::ostream& out, ArtefactPolicy policy) {
  try {
    for (const auto& [path, role] :
         {std::pair{&expected, "expected"}, std::pair{&actual, "actual"}}) {
      std::error_code ec;
      if (!fs::exists(*path, ec))
        throwIo(std::string(role) + " image '" + path->string() + "' does not exist");
    }
    const Image expected_image = readImage(expected);
    const Image actual_image = readImage(actual);
    const DiffResult result = compareImages(expected_image, actual_image, options);
    out << "imgdiff: " << result.summary() << "\n";
    if (out_dir && (!result.within_tolerance || policy == ArtefactPolicy::kAlways)) {
      writeDiffArtefacts(*out_dir, expected_image, actual_image, result, expected.string(),
                         actual.string());
      out << "imgdiff: report " << (*out_dir / "index.html").string() << "\n";
    }
    return result.within_tolerance ? 0 : 1;
  } catch (const Error& e) {
    out << "imgdiff: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {  // e.g. an OpenCV exception on a corrupt file
    out << "imgdiff: error: comparing '" << expected.string() << "' with '" << actual.string()
        << "': " << e.what() << "\n";
    return 2;
  }
}

}  // namespace skinbot::report
