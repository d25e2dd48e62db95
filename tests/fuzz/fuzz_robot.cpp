// libFuzzer target: robot.toml (design::loadRobot without its mesh: TOML parsing, the
// template, skeleton, skin, mass and [[motor_override]] validation the commands run first).
#include "design/robot_spec.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  skinbot::fuzz::useSourceDataDir();
  // The beetle's shape.toml beside the fuzzed robot.toml; no body.obj: with load_mesh false
  // the mesh need not exist, and a robot that embeds its skeleton (`embed = "auto"` or no
  // torso_size_m) then stops at the missing mesh instead of running the template embedding
  // (design work, 15 s CPU on any mesh: remeshing to 20,000 faces and mean-curvature flow),
  // which the fuzzer reported as > 10 s timeouts with a mesh there.
  static const bool linked = skinbot::fuzz::linkIntoScratch("robots/beetle", {"shape.toml"});
  (void)linked;
  const auto path = skinbot::fuzz::writeScratch(data, size, "robot.toml");
  skinbot::fuzz::expectCleanResult([&] { (void)skinbot::design::loadRobot(path, false); });
  return 0;
}
