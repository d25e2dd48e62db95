// libFuzzer target: the PLY mesh reader (io/mesh_io: parseMesh with extension ".ply").
#include <string>

#include "fuzz_util.h"
#include "io/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  skinbot::fuzz::expectCleanResult(
      [&] { (void)skinbot::io::parseMesh(bytes, ".ply", "fuzz.ply", 1.0); });
  return 0;
}
