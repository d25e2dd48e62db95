// libFuzzer target: robot.toml (design::loadRobot without its mesh: TOML parsing, the
// template, skeleton, skin, mass and [[motor_override]] validation the commands run first).
#include "design/robot_spec.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  skinbot::fuzz::useSourceDataDir();
  // The beetle's shape.toml and a 12-face box as body.obj beside the fuzzed robot.toml, so
  // seeds get past `[body]`. Not the beetle's 46k-face mesh: with `embed = "auto"` the loader
  // extracts the skeletal line from the mesh (seconds of remeshing, by design), which the
  // fuzzer reported as a > 10 s timeout in its second 120 s run.
  static const bool linked = skinbot::fuzz::linkIntoScratch("robots/beetle", {"shape.toml"}) &&
                             skinbot::fuzz::writeBox(skinbot::fuzz::scratchDir() / "body.obj");
  (void)linked;
  const auto path = skinbot::fuzz::writeScratch(data, size, "robot.toml");
  skinbot::fuzz::expectCleanResult([&] { (void)skinbot::design::loadRobot(path, false); });
  return 0;
}
