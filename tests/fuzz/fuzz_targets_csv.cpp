// libFuzzer target: joint-target CSVs (pipeline/joint_targets: `[simulation] targets`,
// `[motion] targets_csv`) against a small robot, then sampled as the commands sample them.
#include "fuzz_util.h"
#include "pipeline/joint_targets.h"

namespace {
skinbot::design::RobotSpec smallRobot() {
  skinbot::design::RobotSpec r;
  r.name = "fuzz";
  const char* joints[] = {"", "front_left_hip", "front_left_knee", "tail_1"};
  for (int i = 0; i < 4; ++i) {
    skinbot::design::SkeletonLink l;
    l.name = i == 0 ? "torso" : std::string("link_") + joints[i];
    l.parent = i == 0 ? -1 : 0;
    l.joint_name = joints[i];
    r.links.push_back(l);
  }
  return r;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const skinbot::design::RobotSpec robot = smallRobot();
  const auto path = skinbot::fuzz::writeScratch(data, size, "targets.csv");
  skinbot::fuzz::expectCleanResult([&] {
    const auto t = skinbot::pipeline::readJointTargets(path, robot);
    for (double s : {-1.0, 0.0, 0.01, 0.5, 1.0, 1e9}) (void)t.at(s);
  });
  return 0;
}
