#pragma once
// Helpers of the end-to-end tests of the commands (tests/pipeline, tests/cli): run the skinbot
// binary, make a fresh temporary directory, read and write files, a small scenario.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

namespace skinbot::test {

struct CliResult {
  int code;            ///< exit status (-1 if the process did not exit normally)
  std::string output;  ///< stdout and stderr together
};

#ifndef SKINBOT_PYTHON3
#define SKINBOT_PYTHON3 "/usr/bin/python3"  // Debian's, where python3-jsonschema installs
#endif

/// Validates `summary` (written by `skinbot <command>`) against docs/schemas/<command>.schema.json
/// with docs/schemas/validate_summary.py (python3-jsonschema); a failure of the calling test
/// names every key that does not match.
inline void expectSummaryMatchesSchema(const std::string& command,
                                       const std::filesystem::path& summary) {
  const std::string cmd = std::string(SKINBOT_PYTHON3) +
                          " '" SKINBOT_SOURCE_DIR "/docs/schemas/validate_summary.py' " + command +
                          " '" + summary.string() + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << "summary.json does not match docs/schemas/" << command << ".schema.json:\n"
      << out;
}

/// Runs `skinbot ARGS` and captures its output. When ARGS is a design, run, simulate or plan
/// command with --out DIR and it wrote DIR/summary.json, the summary is checked against its
/// schema (expectSummaryMatchesSchema): every summary the test suite writes is validated.
inline CliResult runSkinbot(const std::string& args) {
  namespace fs = std::filesystem;
  const auto started = fs::file_time_type::clock::now();
  const std::string cmd = std::string(SKINBOT_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  std::istringstream words(args);
  std::string command, w, out_dir;
  words >> command;
  while (words >> w)
    if (w == "--out") words >> out_dir;
  if ((command == "design" || command == "run" || command == "simulate" || command == "plan") &&
      !out_dir.empty()) {
    const fs::path summary = fs::path(out_dir) / "summary.json";
    std::error_code ec;
    if (fs::exists(summary, ec) && fs::last_write_time(summary, ec) >= started)
      expectSummaryMatchesSchema(command, summary);
  }
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// An empty directory <tmp>/skinbot_cli_<name>_<build>; <build> (a hash of the binary's path)
/// keeps the test runs of several checkouts on one machine apart.
inline std::filesystem::path freshCliDir(const std::string& name) {
  const std::string build = std::to_string(std::hash<std::string>{}(SKINBOT_BINARY) % 1000000);
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / ("skinbot_cli_" + name + "_" + build);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// The whole text of a file ("" if it cannot be read).
inline std::string readText(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs a shell command; returns its stdout and stderr together.
inline std::string shellOutput(const std::string& cmd) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  pclose(p);
  return out;
}

/// Writes `text` to the file `p` (replacing it).
inline void writeText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

/// A small scenario for `robot` (low resolution, 2 s video) so a test stays quick; the design
/// stage is off unless `design` says otherwise (its own end-to-end tests are in
/// design_command_test), and so is the plan stage (run_motion_test runs it); `extra_output`
/// goes into [output].
inline std::string smallRunScenario(const std::string& robot, const std::string& extra_output = "",
                                    const std::string& design = "enabled = false\n") {
  return "[scenario]\nname = \"small\"\nrobot = \"" + robot +
         "\"\n[motion]\ngait = \"walk\"\nspeed_m_s = 0.05\n[output]\nwidth_px = 320\nheight_px = "
         "180\n"
         "video_s = 2.0\nfps = 15\n" +
         extra_output + "[planner]\nenabled = false\n[design]\n" + design;
}

}  // namespace skinbot::test
