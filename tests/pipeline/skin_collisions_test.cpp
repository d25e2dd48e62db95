// `skinbot simulate` with skin collision penalties: the capsules are set up, the run is
// stable, and a bad value is refused naming the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "pipeline/cli_util.h"

namespace fs = std::filesystem;

namespace {

std::string scenario(const std::string& collisions) {
  return "[scenario]\nname = \"col\"\nrobot = \"beetle\"\n[motion]\ngait = \"stand\"\n"
         "speed_m_s = 0.0\n[output]\nwidth_px = 320\nheight_px = 180\nfps = 15\n"
         "[simulation]\nduration_s = 0.02\nskin_vertices = 800\ncollisions = \"" +
         collisions + "\"\n";
}

/// Simulates the small standing beetle with `collisions` in a fresh directory.
skinbot::test::CliResult simulate(const std::string& collisions, const fs::path& d) {
  std::ofstream(d / "s.toml") << scenario(collisions);
  return skinbot::test::runSkinbot("simulate " + (d / "s.toml").string() + " --out " +
                                   (d / "out").string());
}

}  // namespace

TEST(SimulateCollisions, BracingCapsulesRunStably) {
  const fs::path d = skinbot::test::freshCliDir("sim_collisions");
  const auto r = simulate("bracing", d);
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(d / "out" / "summary.json");
  const auto s = nlohmann::json::parse(in);
  EXPECT_EQ(s["collisions"], "bracing");
  EXPECT_EQ(s["capsules"].get<int>(), 13);  // one per printed link of the beetle
  EXPECT_EQ(s["steps"].get<int>(), 4);
  EXPECT_LT(s["penetration_max_m"].get<double>(), 1e-3);
  EXPECT_LT(s["glue_violation_max_m"].get<double>(), 1e-6);
}

TEST(SimulateCollisions, UnknownModeIsRefusedNamingTheKey) {
  const fs::path d = skinbot::test::freshCliDir("sim_collisions_bad");
  const auto r = simulate("everything", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("simulation.collisions"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out"));
}
