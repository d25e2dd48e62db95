// libFuzzer target: the PNG input of `skinbot imgdiff` (report::readImage).
#include "fuzz_util.h"
#include "report/image.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = skinbot::fuzz::writeScratch(data, size, "image.png");
  skinbot::fuzz::expectCleanResult([&] { (void)skinbot::report::readImage(path); });
  return 0;
}
