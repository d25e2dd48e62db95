#include "io/input_limits.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "core/error.h"
#include "io/config.h"
#include "io/mesh_io.h"
#include "support/bad_input.h"

using namespace skinbot;
using skinbot::test::badInputMessage;
namespace fs = std::filesystem;

namespace input_limits_test {
fs::path tmp(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / "skinbot_input_limits_test";
  fs::create_directories(d);
  return d / name;
}
void write(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }
/// The message of the Error(kBadInput) io::readMesh gives for a file `name` holding `text`.
std::string meshErrorOf(const std::string& name, const std::string& text) {
  write(tmp(name), text);
  return badInputMessage([&] { (void)io::readMesh(tmp(name)); });
}
/// Sets an environment variable for the scope.
struct ScopedEnv {
  ScopedEnv(const char* name, const char* value) : name_(name) { ::setenv(name, value, 1); }
  ~ScopedEnv() { ::unsetenv(name_); }
  const char* name_;
};
}  // namespace input_limits_test

TEST(InputLimits, PlyDeclaringHundredMillionFacesIsRefusedBeforeReading) {
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float "
      "y\nproperty float z\nelement face 100000000\nproperty list uchar int vertex_indices\n"
      "end_header\n";
  const std::string m = input_limits_test::meshErrorOf("big.ply", header + std::string(36, '\0'));
  EXPECT_NE(m.find("100000000"), std::string::npos) << m;
  EXPECT_NE(m.find("SKINBOT_MAX_MESH_ELEMENTS"), std::string::npos) << m;
  // Within the limit but more than the data holds: refused naming the bytes.
  const std::string s = input_limits_test::meshErrorOf(
      "short.ply",
      "ply\nformat ascii 1.0\nelement vertex 1000\nproperty float x\n"
      "end_header\n0\n");
  EXPECT_NE(s.find("needing at least 1000 bytes"), std::string::npos) << s;
}

TEST(InputLimits, OffCountsAreCheckedAgainstTheLimitAndTheFile) {
  EXPECT_NE(
      input_limits_test::meshErrorOf("big.off", "OFF\n30000000 1 0\n0 0 0\n").find("vertex count"),
      std::string::npos);
  EXPECT_NE(input_limits_test::meshErrorOf("neg.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n-5 0 1 2\n")
                .find("face vertex count"),
            std::string::npos);
}

TEST(InputLimits, TheEnvironmentVariableLowersAndRaisesTheLimit) {
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  input_limits_test::write(input_limits_test::tmp("tri.obj"), tri);
  EXPECT_EQ(io::readMesh(input_limits_test::tmp("tri.obj")).numFaces(), 1);
  {
    input_limits_test::ScopedEnv env("SKINBOT_MAX_MESH_ELEMENTS", "2");
    const std::string m = input_limits_test::meshErrorOf("tri.obj", tri);
    EXPECT_NE(m.find("3 elements is above the limit of 2 (set SKINBOT_MAX_MESH_ELEMENTS"),
              std::string::npos)
        << m;
  }
  {
    input_limits_test::ScopedEnv env("SKINBOT_MAX_MESH_ELEMENTS", "lots");
    EXPECT_NE(input_limits_test::meshErrorOf("tri.obj", tri).find("positive integer"),
              std::string::npos);
  }
  {
    input_limits_test::ScopedEnv env("SKINBOT_MAX_INPUT_BYTES", "10");
    EXPECT_NE(input_limits_test::meshErrorOf("tri.obj", tri).find("SKINBOT_MAX_INPUT_BYTES"),
              std::string::npos);
  }
}

TEST(InputLimits, ConfigFilesAboveTheConfigLimitAreRefused) {
  input_limits_test::write(input_limits_test::tmp("big.toml"),
                           "a = 1\n" + std::string(4096, '#') + "\n");
  input_limits_test::ScopedEnv env("SKINBOT_MAX_CONFIG_BYTES", "1000");
  const std::string m =
      badInputMessage([&] { (void)io::loadToml(input_limits_test::tmp("big.toml")); });
  EXPECT_NE(m.find("SKINBOT_MAX_CONFIG_BYTES"), std::string::npos) << m;
}
