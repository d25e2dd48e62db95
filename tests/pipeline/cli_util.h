#pragma once
// Helpers of the end-to-end tests: run the skinbot binary, make a fresh temporary directory.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace skinbot::test {

struct CliResult {
  int code;            ///< exit status (-1 if the process did not exit normally)
  std::string output;  ///< stdout and stderr together
};

/// Runs `skinbot ARGS` and captures its output.
inline CliResult runSkinbot(const std::string& args) {
  const std::string cmd = std::string(SKINBOT_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// An empty directory <tmp>/skinbot_cli_<name>.
inline std::filesystem::path freshCliDir(const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() / ("skinbot_cli_" + name);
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

}  // namespace skinbot::test
