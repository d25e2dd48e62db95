// A mesh-only robot takes the one route too: the cow (a third-party mesh) is designed at the
// simulation's resolution and stands on its hooves (issue "one route": 1 s, finite, the
// torso drops less than 2 cm). Reduced to 0.5 s unless SKINBOT_FULL=1.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "pipeline/cli_util.h"

namespace fs = std::filesystem;

TEST(SimulateCow, StandsOnItsHoovesWithTheDesignedSkin) {
  const bool full = std::getenv("SKINBOT_FULL") != nullptr;
  const fs::path d = skinbot::test::freshCliDir("cow_stand");
  std::string sc = skinbot::test::readText(fs::path(SKINBOT_SOURCE_DIR) / "examples/cow_stand.toml");
  ASSERT_FALSE(sc.empty());
  if (!full) sc.replace(sc.find("duration_s = 1.0"), 16, "duration_s = 0.5");
  sc.replace(sc.find("video = true"), 12, "video = false");
  std::ofstream(d / "s.toml") << sc;
  const auto r = skinbot::test::runSkinbot("simulate " + (d / "s.toml").string() + " --out " +
                                           (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(d / "out/summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s["robot"], "cow");
  EXPECT_EQ(s["steps"], s["steps_requested"]);
  EXPECT_TRUE(s["failure"].is_null()) << s["failure"];
  EXPECT_LT(std::abs(s["root_drop_m"].get<double>()), 0.02) << "the torso sank";
  EXPECT_LT(s["glue_violation_max_m"].get<double>(), 1e-6);
  EXPECT_LT(s["penetration_max_m"].get<double>(), 2e-3);
  // The designed cow weighs what its robot file declares (17 kg): skeleton + skin.
  EXPECT_NEAR(s["weight_kg"].get<double>(), 17.0, 1e-6);
  // Every number of every frame is finite.
  std::ifstream csv(d / "out/frames.csv");
  std::string line;
  std::getline(csv, line);
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    std::stringstream ss(line);
    std::string cell;
    int col = 0;
    while (std::getline(ss, cell, ',')) {
      ++col;
      if (cell.empty()) continue;  // no COP while nothing touches
      EXPECT_TRUE(std::isfinite(std::stod(cell))) << "row " << rows << " column " << col;
    }
  }
  EXPECT_EQ(rows, s["steps"].get<int>());
}
