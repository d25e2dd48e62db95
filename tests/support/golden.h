#pragma once
/// Golden-image assertions for GoogleTest (header-only; include as "support/golden.h").
///
///   skinbot::test::expectMatchesGolden(image, "render/beetle_front", {}, gl_renderer);
///
/// compares `image` with SKINBOT_GOLDEN_DIR/<name>.png using report::compareImages.
///  - SKINBOT_UPDATE_GOLDEN=1 in the environment: (re)writes the golden and its sidecar
///    instead of comparing (unchanged files are left alone) and prints what it did.
///  - Missing golden: the test fails with the command that creates it.
///  - Mismatch: the diff report (expected.png, actual.png, diff.png, index.html) goes to
///    <build>/Testing/imgdiff/<name>/ (or $SKINBOT_GOLDEN_ARTEFACTS/<name>/, or
///    $TMPDIR/skinbot_imgdiff/<name>/ outside a build tree) and the test fails with the
///    diff summary.
/// Each golden <name>.png has a sidecar <name>.txt with one line "renderer: <string>",
/// the GL_RENDERER / Mesa version string given when the golden was written (empty for
/// images that are not GL renders). A failing comparison mentions a renderer that
/// differs from the sidecar's, since another rasteriser (softpipe vs llvmpipe, another
/// Mesa) changes pixels. See docs/golden_images.md.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>
#include <source_location>
#include <string>
#include <system_error>

#include "io/atomic_file.h"
#include "report/image.h"
#include "report/imgdiff/image_diff.h"
#include "report/imgdiff/imgdiff_command.h"

namespace skinbot::test {

/// Where goldens live, where mismatch reports go, and whether to rewrite goldens.
struct GoldenSettings {
  std::filesystem::path golden_dir;     ///< holds <name>.png and <name>.txt
  std::filesystem::path artefact_root;  ///< a mismatch report goes to artefact_root/<name>/
  bool update = false;                  ///< (re)write goldens instead of comparing
};

namespace golden_detail {

inline std::string getEnv(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::string(v) : std::string();
}

/// Sidecar text for a renderer string.
inline std::string sidecarText(const std::string& renderer) {
  return "renderer: " + renderer + "\n";
}

/// Renderer recorded in a sidecar file, or nullopt when there is none (or no such line).
inline std::optional<std::string> readSidecarRenderer(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::nullopt;
  const std::string text = io::readFile(path);
  const std::string key = "renderer: ";
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(pos, end - pos);
    if (line.rfind(key, 0) == 0) return line.substr(key.size());
    if (line == "renderer:") return std::string();
    pos = end + 1;
  }
  return std::nullopt;
}

/// Names are relative paths of [A-Za-z0-9_-.] segments without "." or "..".
inline bool validName(const std::string& name) {
  if (name.empty() || name.front() == '/' || name.back() == '/') return false;
  size_t start = 0;
  while (start <= name.size()) {
    size_t end = name.find('/', start);
    if (end == std::string::npos) end = name.size();
    const std::string seg = name.substr(start, end - start);
    if (seg.empty() || seg == "." || seg == "..") return false;
    for (const char c : seg)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
        return false;
    start = end + 1;
  }
  return true;
}

}  // namespace golden_detail

/// Settings from the build and the environment: golden_dir = SKINBOT_GOLDEN_DIR (compile
/// definition); update = SKINBOT_UPDATE_GOLDEN set to anything but "" or "0";
/// artefact_root = $SKINBOT_GOLDEN_ARTEFACTS, else <build>/Testing/imgdiff (the build
/// tree holding SKINBOT_BINARY), else $TMPDIR/skinbot_imgdiff.
inline GoldenSettings defaultGoldenSettings() {
#ifndef SKINBOT_GOLDEN_DIR
#error "support/golden.h needs the SKINBOT_GOLDEN_DIR compile definition (set for tests/ targets)"
#endif
  namespace fs = std::filesystem;
  GoldenSettings s;
  s.golden_dir = SKINBOT_GOLDEN_DIR;
  const std::string update = golden_detail::getEnv("SKINBOT_UPDATE_GOLDEN");
  s.update = !update.empty() && update != "0";
  const std::string override_root = golden_detail::getEnv("SKINBOT_GOLDEN_ARTEFACTS");
  if (!override_root.empty()) {
    s.artefact_root = override_root;
    return s;
  }
#ifdef SKINBOT_BINARY
  {
    // SKINBOT_BINARY is <build>/src/skinbot.
    const fs::path build = fs::path(SKINBOT_BINARY).parent_path().parent_path();
    std::error_code ec;
    if (fs::exists(build / "CMakeCache.txt", ec)) {
      s.artefact_root = build / "Testing" / "imgdiff";
      return s;
    }
  }
#endif
  std::error_code ec;
  fs::path tmp = fs::temp_directory_path(ec);  // honours $TMPDIR
  if (ec) tmp = "/tmp";
  s.artefact_root = tmp / "skinbot_imgdiff";
  return s;
}

/// Compares `actual` with settings.golden_dir/<name>.png (or rewrites it when
/// settings.update), as described at the top of this file. `renderer` is the
/// GL_RENDERER / Mesa version string of the run that produced `actual` ("" if none).
/// Returns success, or failure with a message naming the golden, the diff summary, the
/// report directory and, where they differ, both renderer strings.
inline ::testing::AssertionResult matchesGolden(const report::Image& actual,
                                                const std::string& name,
                                                const report::DiffOptions& options,
                                                const std::string& renderer,
                                                const GoldenSettings& settings) {
  namespace fs = std::filesystem;
  if (!golden_detail::validName(name))
    return ::testing::AssertionFailure()
           << "golden name '" << name
           << "' is invalid: use a relative path of letters, digits, '_', '-', '.' segments";
  const fs::path png = settings.golden_dir / (name + ".png");
  const fs::path sidecar = settings.golden_dir / (name + ".txt");
  try {
    std::error_code ec;
    const bool have_golden = fs::exists(png, ec);
    const std::optional<std::string> recorded = golden_detail::readSidecarRenderer(sidecar);

    if (settings.update) {
      std::string before = "new";
      if (have_golden) {
        try {
          const report::DiffResult old =
              report::compareImages(report::readImage(png), actual, options);
          if (old.identical && recorded == renderer)
            return ::testing::AssertionSuccess() << "golden '" << png.string() << "' unchanged";
          before = "was " + old.summary();
        } catch (const std::exception& e) {  // an unreadable golden is simply replaced
          before = std::string("old one unreadable: ") + e.what();
        }
      }
      report::writePng(png, actual);
      io::writeFileAtomic(sidecar, golden_detail::sidecarText(renderer));
      std::cout << "[ golden   ] SKINBOT_UPDATE_GOLDEN: wrote " << png.string() << " and "
                << sidecar.filename().string() << " (" << before << "; renderer '" << renderer
                << "')" << std::endl;
      return ::testing::AssertionSuccess() << "golden '" << png.string() << "' written";
    }

    if (!have_golden)
      return ::testing::AssertionFailure()
             << "golden image '" << png.string() << "' does not exist. Create it with\n"
             << "  SKINBOT_UPDATE_GOLDEN=1 make test\n"
             << "(or SKINBOT_UPDATE_GOLDEN=1 ctest -R <this test>), look at it, and commit it "
             << "together with " << sidecar.filename().string() << ".";

    const report::Image expected = report::readImage(png);
    const report::DiffResult r = report::compareImages(expected, actual, options);
    if (r.within_tolerance) return ::testing::AssertionSuccess() << r.summary();

    ::testing::AssertionResult failure = ::testing::AssertionFailure();
    failure << "image differs from golden '" << png.string() << "': " << r.summary();
    const fs::path report_dir = settings.artefact_root / name;
    try {
      report::writeDiffArtefacts(report_dir, expected, actual, r, png.string(),
                                 "actual (" + name + ")");
      failure << "\n  report: " << (report_dir / "index.html").string();
    } catch (const std::exception& e) {
      failure << "\n  (could not write the diff report: " << e.what() << ")";
    }
    if (!recorded)
      failure << "\n  note: no renderer sidecar '" << sidecar.string()
              << "'; this run used renderer '" << renderer << "'";
    else if (*recorded != renderer)
      failure << "\n  note: renderer differs: golden recorded with '" << *recorded
              << "', this run used '" << renderer
              << "' (another rasteriser or Mesa version changes pixels)";
    failure << "\n  if the new image is right: SKINBOT_UPDATE_GOLDEN=1 make test, review, commit.";
    return failure;
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "golden '" << png.string() << "': " << e.what();
  }
}

/// GoogleTest check: adds a non-fatal failure when `actual` does not match the golden
/// `name` (see the top of this file); with SKINBOT_UPDATE_GOLDEN=1 rewrites it instead.
/// `name`: relative path without extension, e.g. "render/beetle_front".
/// `renderer`: GL_RENDERER and Mesa version of this run (recorded in the sidecar).
/// `where`: leave defaulted; failures are reported at the caller's file and line.
inline void expectMatchesGolden(
    const report::Image& actual, const std::string& name, const report::DiffOptions& options = {},
    const std::string& renderer = "",
    const std::source_location& where = std::source_location::current()) {
  const ::testing::AssertionResult r =
      matchesGolden(actual, name, options, renderer, defaultGoldenSettings());
  if (!r) ADD_FAILURE_AT(where.file_name(), static_cast<int>(where.line())) << r.message();
}

}  // namespace skinbot::test
