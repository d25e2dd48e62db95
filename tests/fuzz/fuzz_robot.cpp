// libFuzzer target: robot.toml (design::loadRobot without its mesh: TOML parsing, the
// template, skeleton, skin, mass and [[motor_override]] validation the commands run first).
#include "design/robot_spec.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  skinbot::fuzz::useSourceDataDir();
  // The beetle's shape and mesh beside the fuzzed robot.toml, so seeds get past `[body]`.
  static const bool linked =
      skinbot::fuzz::linkIntoScratch("robots/beetle", {"body.obj", "shape.toml"});
  (void)linked;
  const auto path = skinbot::fuzz::writeScratch(data, size, "robot.toml");
  skinbot::fuzz::expectCleanResult([&] { (void)skinbot::design::loadRobot(path, false); });
  return 0;
}
