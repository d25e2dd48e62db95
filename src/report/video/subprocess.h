#pragma once
/// Running an external program (ffmpeg, ffprobe) without a shell, capturing its output.
#include <string>
#include <vector>

namespace skinbot::report::video {

/// Outcome of runProgram.
struct ProgramResult {
  bool launched = false;  ///< false: the program could not be started (e.g. not on PATH)
  int exit_code = -1;     ///< exit status when it exited normally; -1 when killed by a signal
  std::string out;        ///< everything it wrote to stdout
  std::string err;        ///< everything it wrote to stderr
};

/// Runs argv[0] (looked up on PATH) with arguments argv[1..], stdin closed, and waits for it.
/// Never throws for a failing program; check launched and exit_code.
/// Precondition: argv is non-empty.
ProgramResult runProgram(const std::vector<std::string>& argv);

}  // namespace skinbot::report::video
