#pragma once
// Short names of the command-test helpers (cli_util.h) that the tests/pipeline files call
// unqualified: one definition for all of them (they share translation units in unity builds).
#include <filesystem>
#include <string>

#include "pipeline/cli_util.h"

namespace {

using Result = skinbot::test::CliResult;
inline Result run(const std::string& args) { return skinbot::test::runSkinbot(args); }
inline std::filesystem::path freshDir(const std::string& name) {
  return skinbot::test::freshCliDir(name);
}
inline void write(const std::filesystem::path& p, const std::string& s) {
  skinbot::test::writeText(p, s);
}

}  // namespace
