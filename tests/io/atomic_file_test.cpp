#include "io/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"

namespace fs = std::filesystem;
using namespace skinbot;

TEST(AtomicFile, WritesAndReplacesWithoutLeavingTemporaries) {
  const fs::path dir = fs::temp_directory_path() / "skinbot_atomic_test";
  fs::remove_all(dir);
  const fs::path p = dir / "sub" / "a.txt";
  io::writeFileAtomic(p, "first");
  io::writeFileAtomic(p, "second");
  EXPECT_EQ(io::readFile(p), "second");
  int n = 0;
  for (auto& e : fs::directory_iterator(p.parent_path())) (void)e, ++n;
  EXPECT_EQ(n, 1) << "a temporary file was left behind";
  fs::remove_all(dir);
}

TEST(AtomicFile, FailedWriterLeavesNothing) {
  const fs::path dir = fs::temp_directory_path() / "skinbot_atomic_test2";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path p = dir / "b.bin";
  EXPECT_THROW(io::writeViaTempFile(p,
                                    [](const fs::path& tmp) {
                                      io::writeFileAtomic(tmp, "partial");
                                      throwIo("simulated failure");
                                    }),
               Error);
  EXPECT_FALSE(fs::exists(p));
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(AtomicFile, ReadMissingFileNamesPath) {
  try {
    io::readFile("/nonexistent/skinbot/file.toml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/skinbot/file.toml"), std::string::npos);
  }
}
