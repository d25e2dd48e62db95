#pragma once
/// Shared by the libFuzzer harnesses (tests/fuzz/fuzz_<reader>.cpp): a reader either returns
/// or throws skinbot::Error; any other exception (std::bad_alloc, std::length_error, a
/// nlohmann::json error, ...) is a finding and aborts, so libFuzzer saves the input.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <system_error>

#include "core/error.h"

namespace skinbot::fuzz {

/// Runs `read`; returns normally on success or on skinbot::Error, aborts on anything else.
template <typename Fn>
void expectCleanResult(Fn read) {
  try {
    read();
  } catch (const skinbot::Error&) {
    // A clean, user-facing rejection.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: a reader threw a non-skinbot exception: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz: a reader threw a non-std exception\n");
    std::abort();
  }
}

/// A per-process scratch directory ($TMPDIR/skinbot-fuzz-<pid>), created on first use.
inline const std::filesystem::path& scratchDir() {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d =
        std::filesystem::temp_directory_path() / ("skinbot-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

/// Writes the fuzzer's bytes to scratchDir()/name and returns the path.
inline std::filesystem::path writeScratch(const uint8_t* data, size_t size,
                                          const std::string& name) {
  const std::filesystem::path p = scratchDir() / name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p;
}

/// Symlinks source-tree files (`dir` relative to the source tree) into scratchDir().
inline bool linkIntoScratch(const std::string& dir, std::initializer_list<const char*> names) {
  for (const char* n : names) {
    std::error_code ec;
    std::filesystem::create_symlink(std::filesystem::path(SKINBOT_SOURCE_DIR) / dir / n,
                                    scratchDir() / n, ec);
  }
  return true;
}

/// The source tree (set by CMake), so built-in robots and templates resolve.
inline void useSourceDataDir() {
  static const bool done = [] {
    ::setenv("SKINBOT_DATA_DIR", SKINBOT_SOURCE_DIR, 0);
    return true;
  }();
  (void)done;
}

}  // namespace skinbot::fuzz
