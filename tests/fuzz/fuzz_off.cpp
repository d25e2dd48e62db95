// libFuzzer target: the OFF mesh reader (io/mesh_io: parseMesh with extension ".off").
#include <string>

#include "fuzz_util.h"
#include "io/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  skinbot::fuzz::expectCleanResult(
      [&] { (void)skinbot::io::parseMesh(bytes, ".off", "fuzz.off", 1.0); });
  return 0;
}
