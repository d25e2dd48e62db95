// Every input kept from fuzzing and from the readers' hardening (tests/io/fuzz_regressions/
// <reader>/, README "Robustness") fed to its reader: it must return or throw skinbot::Error
// naming the file, never crash, hang, run out of memory or throw anything else. The libFuzzer
// harnesses that found them are tests/fuzz/fuzz_<reader>.cpp.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <map>
#include <string>

#include "core/error.h"
#include "design/robot_spec.h"
#include "io/mesh_io.h"
#include "pipeline/joint_targets.h"
#include "pipeline/scenario.h"
#include "pipeline/variants.h"
#include "report/image.h"

using namespace skinbot;
namespace fs = std::filesystem;

namespace fuzz_regressions_test {

design::RobotSpec smallRobot() {
  design::RobotSpec r;
  r.name = "fuzz";
  const char* joints[] = {"", "front_left_hip", "front_left_knee", "tail_1"};
  for (int i = 0; i < 4; ++i) {
    design::SkeletonLink l;
    l.name = i == 0 ? "torso" : std::string("link_") + joints[i];
    l.parent = i == 0 ? -1 : 0;
    l.joint_name = joints[i];
    r.links.push_back(l);
  }
  return r;
}

const std::map<std::string, std::function<void(const fs::path&)>>& readers() {
  static const std::map<std::string, std::function<void(const fs::path&)>> r = {
      {"obj", [](const fs::path& p) { (void)io::readMesh(p); }},
      {"stl", [](const fs::path& p) { (void)io::readMesh(p); }},
      {"ply", [](const fs::path& p) { (void)io::readMesh(p); }},
      {"off", [](const fs::path& p) { (void)io::readMesh(p); }},
      {"robot", [](const fs::path& p) { (void)design::loadRobot(p, false); }},
      {"scenario",
       [](const fs::path& p) {
         if (pipeline::scenarioHasVariants(p))
           (void)pipeline::loadVariants(p);
         else
           (void)pipeline::loadScenario(p);
       }},
      {"targets_csv",
       [](const fs::path& p) {
         const auto t = pipeline::readJointTargets(p, fuzz_regressions_test::smallRobot());
         for (double s : {-1.0, 0.0, 0.5, 1e9}) (void)t.at(s);
       }},
      {"png", [](const fs::path& p) { (void)report::readImage(p); }},
  };
  return r;
}

}  // namespace fuzz_regressions_test

TEST(FuzzRegressions, EveryKeptInputGivesAResultOrACleanError) {
  const fs::path root = fs::path(SKINBOT_SOURCE_DIR) / "tests/io/fuzz_regressions";
  int files = 0, errors = 0;
  for (const auto& [dir, read] : fuzz_regressions_test::readers()) {
    if (!fs::is_directory(root / dir)) continue;
    for (const auto& entry : fs::directory_iterator(root / dir)) {
      const fs::path& p = entry.path();
      ++files;
      try {
        read(p);
      } catch (const Error& e) {
        ++errors;
        EXPECT_NE(std::string(e.what()).find(p.filename().string()), std::string::npos)
            << p << ": the message must name the file: " << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << p << ": threw a non-skinbot exception: " << e.what();
      }
    }
  }
  EXPECT_GE(files, 8) << "regression inputs missing under " << root;
  EXPECT_GT(errors, 0);
}
