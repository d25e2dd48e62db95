#pragma once
// Helpers of the install and package tests: run a shell command, a fresh temporary directory
// (reading a file: skinbot::test::readText, pipeline/cli_util.h).
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "pipeline/cli_util.h"  // readText

namespace skinbot::install_test {

struct Result {
  int code;            ///< exit status (-1 if the process did not exit normally)
  std::string output;  ///< stdout and stderr together
};

/// Runs `cmd` with /bin/sh; stdout and stderr together.
inline Result run(const std::string& cmd) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// An empty directory <tmp>/skinbot_install_<name>_<pid>.
inline std::filesystem::path freshDir(const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() /
                                  ("skinbot_install_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace skinbot::install_test
