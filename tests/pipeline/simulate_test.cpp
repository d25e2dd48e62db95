// `skinbot simulate` end to end (src/pipeline/simulate.cpp): the run directory, the summary
// figures, momentum without gravity or contact, and a bad targets file refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "pipeline/cli_short_names.h"
#include "pipeline/cli_util.h"

namespace fs = std::filesystem;

TEST(Cli, SimulateWritesFramesVideoAndSummary) {
  const fs::path d = freshDir("simulate");
  write(d / "s.toml",
        "[scenario]\nname = \"stand\"\nrobot = \"beetle\"\n[motion]\ngait = \"stand\"\ntimestep_s "
        "= 0.005\n"
        "[simulation]\nduration_s = 0.05\ndrive = \"servo\"\nskin_vertices = 1200\n"
        "[output]\nwidth_px = 320\nheight_px = 180\nfps = 50\n");
  const Result r = run("simulate " + (d / "s.toml").string() + " --out " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f :
       {"summary.json", "frames.csv", "skin_positions.bin", "video/simulation.mp4", "report.pdf"})
    EXPECT_TRUE(fs::exists(d / "out" / f)) << f;
  std::ifstream in(d / "out/summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s["steps"], 10);
  for (const char* k :
       {"step_time_ms_median", "glue_violation_max_m", "penetration_max_m", "energy_j"})
    EXPECT_TRUE(s[k].is_number()) << k;
  EXPECT_LT(s["glue_violation_max_m"].get<double>(), 1e-6);
  EXPECT_LT(s["penetration_max_m"].get<double>(), 1e-3);
  EXPECT_LE(s["torque_max_nm"].get<double>(), 1.96 + 1e-9);
  // Standing still: the ground carries the weight.
  EXPECT_NEAR(s["contact_normal_force_final_n"].get<double>(), s["weight_n"].get<double>(),
              0.05 * s["weight_n"].get<double>());
}

TEST(Cli, SimulateWithoutGravityOrContactReportsMomentumDrift) {
  const fs::path d = freshDir("simulate_free");
  write(d / "s.toml",
        "[scenario]\nname = \"free\"\nrobot = \"beetle\"\n[motion]\ntimestep_s = 0.005\n"
        "[simulation]\nduration_s = 0.05\ndrive = \"torque\"\nskin_vertices = 1200\ngravity = "
        "false\ncontact = false\n"
        "skin_damping_per_s = 0.0\n"  // mass-proportional damping would damp the translation itself

        "initial_velocity = [0.1, 0.0, 0.05, 0.0, 0.0, 0.3, 0,0,0,0,0,0,0,0,0,0,0,0]\n"
        "[output]\nvideo = false\nreport = false\n");
  const Result r = run("simulate " + (d / "s.toml").string() + " --out " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(d / "out/summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  ASSERT_TRUE(s.contains("momentum_drift_rel"));
  EXPECT_LT(s["momentum_drift_rel"].get<double>(), 1e-3);
}

TEST(Cli, SimulateRejectsABadTargetsFile) {
  const fs::path d = freshDir("simulate_bad");
  write(d / "t.csv", "time_s,front_left_knee,no_such_joint\n0,0,0\n");
  write(d / "s.toml",
        "[scenario]\nname = \"bad\"\nrobot = \"beetle\"\n[simulation]\ntargets = \"t.csv\"\n");
  const Result r = run("simulate " + (d / "s.toml").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("no_such_joint"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out"));
}
