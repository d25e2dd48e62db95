#pragma once
/// PDF checks for GoogleTest with poppler (pdftotext, pdftoppm) and qpdf (header-only;
/// include as "support/pdf_tools.h").
///
///   skinbot::test::expectCleanPdf(pdf);            // qpdf --check 0, pdftoppm silent
///   const std::string text = skinbot::test::pdfText(pdf);
///
/// A missing tool fails the test (it does not skip) and says to run scripts/install_deps.sh.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace skinbot::test {

/// Absolute path of the program `name`, looked for on PATH, then in /usr/bin and
/// /usr/local/bin; "" when it is not found.
inline std::string findTool(const std::string& name) {
  std::string dirs = std::getenv("PATH") ? std::getenv("PATH") : "";
  dirs += ":/usr/bin:/usr/local/bin";
  std::stringstream ss(dirs);
  for (std::string d; std::getline(ss, d, ':');) {
    if (d.empty()) continue;
    const std::filesystem::path p = std::filesystem::path(d) / name;
    if (::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "";
}

/// findTool(name), failing the current test when it is missing, with the package to install.
inline std::string requireTool(const std::string& name, const std::string& package) {
  const std::string p = findTool(name);
  if (p.empty())
    ADD_FAILURE() << "'" << name << "' (Debian package " << package
                  << ") not found on PATH, /usr/bin or /usr/local/bin: run "
                     "scripts/install_deps.sh";
  return p;
}

/// Exit status and output of a command.
struct ToolResult {
  int code = -1;    ///< exit status; -1 when the tool is missing or did not exit normally
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

namespace detail {
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
inline std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace detail

/// Runs `tool` (an absolute path from requireTool; "" gives code -1) with `args` (already
/// quoted) and captures stdout and stderr apart.
inline ToolResult runTool(const std::string& tool, const std::string& args) {
  ToolResult r;
  if (tool.empty()) return r;
  static int serial = 0;
  const std::filesystem::path base =
      std::filesystem::temp_directory_path() /
      ("skinbot_pdf_tool_" + std::to_string(::getpid()) + "_" + std::to_string(serial++));
  const std::string cmd = detail::quoted(tool) + " " + args + " > " +
                          detail::quoted(base.string() + ".out") + " 2> " +
                          detail::quoted(base.string() + ".err");
  const int status = std::system(cmd.c_str());
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = detail::slurp(base.string() + ".out");
  r.err = detail::slurp(base.string() + ".err");
  std::filesystem::remove(base.string() + ".out");
  std::filesystem::remove(base.string() + ".err");
  return r;
}

/// The text of `pdf` (pdftotext, UTF-8, reading order; `layout` keeps the columns).
inline std::string pdfText(const std::filesystem::path& pdf, bool layout = false) {
  const std::string tool = requireTool("pdftotext", "poppler-utils");
  const ToolResult r = runTool(tool, std::string(layout ? "-layout " : "") + "-enc UTF-8 " +
                                         detail::quoted(pdf.string()) + " -");
  EXPECT_EQ(r.code, 0) << "pdftotext " << pdf << ": " << r.err;
  return r.out;
}

/// Checks that `pdf` is valid for qpdf (`qpdf --check` exits 0: no errors, no warnings) and
/// that poppler renders every page without a word on stderr (`pdftoppm`, e.g. "Syntax
/// Warning: Invalid 'begincidrange' operator in ToUnicode CMap").
inline void expectCleanPdf(const std::filesystem::path& pdf) {
  const std::string qpdf = requireTool("qpdf", "qpdf");
  const ToolResult q = runTool(qpdf, "--check " + detail::quoted(pdf.string()));
  EXPECT_EQ(q.code, 0) << "qpdf --check " << pdf << " (0 ok, 2 errors, 3 warnings):\n"
                       << q.out << q.err;
  const std::string ppm = requireTool("pdftoppm", "poppler-utils");
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("skinbot_pdftoppm_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const ToolResult p = runTool(ppm, "-r 20 -png " + detail::quoted(pdf.string()) + " " +
                                        detail::quoted((dir / "p").string()));
  EXPECT_EQ(p.code, 0) << "pdftoppm " << pdf << ": " << p.err;
  EXPECT_EQ(p.err, "") << "poppler warns while rendering " << pdf;
  std::filesystem::remove_all(dir);
}

}  // namespace skinbot::test
