// `skinbot simulate` with skin collision penalties: the capsules are set up, the run is
// stable, and a bad value is refused naming the key.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/cli_util.h"

namespace fs = std::filesystem;

namespace {

int runCmd(const std::string& args, std::string* out) {
  const auto r = skinbot::test::runSkinbot(args);
  *out += r.output;
  return r.code;
}

std::string scenario(const std::string& collisions) {
  return "[scenario]\nname = \"col\"\nrobot = \"beetle\"\n[motion]\ngait = \"stand\"\n"
         "speed_m_s = 0.0\n[output]\nwidth_px = 320\nheight_px = 180\nfps = 15\n"
         "[simulation]\nduration_s = 0.02\nskin_vertices = 800\ncollisions = \"" +
         collisions + "\"\n";
}

}  // namespace

TEST(SimulateCollisions, BracingCapsulesRunStably) {
  const fs::path d = fs::temp_directory_path() / "skinbot_cli_sim_collisions";
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream(d / "s.toml") << scenario("bracing");
  std::string out;
  ASSERT_EQ(runCmd("simulate " + (d / "s.toml").string() + " --out " + (d / "out").string(), &out),
            0)
      << out;
  std::ifstream in(d / "out" / "summary.json");
  const auto s = nlohmann::json::parse(in);
  EXPECT_EQ(s["collisions"], "bracing");
  EXPECT_EQ(s["capsules"].get<int>(), 13);  // one per printed link of the beetle
  EXPECT_EQ(s["steps"].get<int>(), 4);
  EXPECT_LT(s["penetration_max_m"].get<double>(), 1e-3);
  EXPECT_LT(s["glue_violation_max_m"].get<double>(), 1e-6);
}

TEST(SimulateCollisions, UnknownModeIsRefusedNamingTheKey) {
  const fs::path d = fs::temp_directory_path() / "skinbot_cli_sim_collisions_bad";
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream(d / "s.toml") << scenario("everything");
  std::string out;
  EXPECT_EQ(runCmd("simulate " + (d / "s.toml").string() + " --out " + (d / "out").string(), &out),
            2);
  EXPECT_NE(out.find("simulation.collisions"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(d / "out"));
}
