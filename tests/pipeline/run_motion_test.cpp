// `skinbot run` with its plan stage (src/pipeline/run_scenario.cpp, run_motion.cpp): the plan
// of `skinbot plan` in RUN_DIR/motion/, its verdict and figures in the run's summary and report,
// the exit code of the verdict; the figures' table of the report (runMotionReportData).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "pipeline/cli_short_names.h"
#include "pipeline/cli_util.h"
#include "pipeline/run_motion.h"
#include "pipeline/tiny_trot.h"

namespace fs = std::filesystem;

namespace {

/// The plan test's tiny trot, designed at its simulation's 1,200 vertices without fabrication.
const std::string kRunTrot = skinbot::test::tinyTrotScenario(
    "tiny_trot_run", "[design]\nskin_vertices = 1200\nfabrication = false\n", "video_s = 1.0\n");

}  // namespace

TEST(RunMotion, RunPlansChecksAndReportsTheMotion) {
  const fs::path d = freshDir("run_motion");
  write(d / "s.toml", kRunTrot);
  const fs::path out = d / "out";
  const Result r = run("run " + (d / "s.toml").string() + " --out " + out.string());
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.output;
  for (const char* f : {"summary.json", "report.pdf", "motion/summary.json", "motion/report.pdf",
                        "motion/video/plan_simulation.mp4", "motion/servo/servo_program.csv",
                        "motion/plan/plan.csv", "motion/plan/simulation.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto s = nlohmann::json::parse(skinbot::test::readText(out / "summary.json"));
  const auto ms = nlohmann::json::parse(skinbot::test::readText(out / "motion/summary.json"));
  // The run's verdict is the plan stage's, and so is its exit code.
  ASSERT_TRUE(s["motion"]["feasible"].is_boolean()) << s["motion"];
  EXPECT_EQ(s["motion"]["feasible"], ms["feasible"]);
  EXPECT_EQ(r.code, ms["feasible"].get<bool>() ? 0 : 1);
  EXPECT_EQ(s["motion"]["binding_constraints"], ms["binding_constraints"]);
  EXPECT_EQ(s["motion"]["simulation"], ms["simulation"]);
  EXPECT_EQ(s["motion"]["frames"], 21);
  EXPECT_EQ(s["per_frame_optimization_s"], ms["per_frame_optimization_s"]);
  // Every stage ran: none is listed as missing any more.
  const auto& stages = s["stages_run"];
  EXPECT_NE(std::find(stages.begin(), stages.end(), "motion"), stages.end()) << stages;
  EXPECT_TRUE(s["stages_not_yet_available"].empty()) << s["stages_not_yet_available"];
  EXPECT_EQ(s["outputs"]["motion_report"], "motion/report.pdf");
  // The run report has the motion section, with the figures of the simulated plan.
  const std::string text =
      skinbot::test::shellOutput("pdftotext " + (out / "report.pdf").string() + " -");
  EXPECT_NE(text.find("Motion: the plan checked in the full simulation"), std::string::npos);
  EXPECT_NE(text.find("simulated baseline"), std::string::npos);
  EXPECT_NE(text.find(ms["feasible"].get<bool>() ? "Feasible: the full simulation confirms"
                                                 : "No feasible plan"),
            std::string::npos);
}

TEST(RunMotion, ReportTableWritesUnitsAndCountsAndSaysWhatBinds) {
  nlohmann::json m;
  m["feasible"] = false;
  m["gait"] = "walk";
  m["frames"] = 201;
  m["timestep_s"] = 0.005;
  m["youngs_modulus_pa"] = 1e6;
  m["plan"] = {{"distance_m", 0.0498}, {"backward_slips", 0},
               {"torque_max_nm", {{"a", 0.5}, {"b", 1.2}}},
               {"saturated_fraction", {{"a", 0.0}, {"b", 0.25}}}};
  m["simulation"] = {{"distance_m", 0.0189}, {"backward_slips", 2}};
  m["baseline"] = nullptr;
  m["binding_constraints"] = {{{"kind", "motor"}, {"name", "b"}, {"detail", "at its limit"}}};
  const nlohmann::json d = skinbot::pipeline::runMotionReportData(m);
  EXPECT_EQ(d["timestep"], "5.00 ms");
  EXPECT_EQ(d["modulus"], "1.00 MPa");
  EXPECT_EQ(d["has_binding"], true);
  EXPECT_EQ(d["binding"][0]["name"], "b");
  auto row = [&](const std::string& q) {
    for (const auto& r : d["rows"])
      if (r["quantity"] == q) return r;
    ADD_FAILURE() << "no row " << q;
    return nlohmann::json();
  };
  EXPECT_EQ(row("distance")["plan"], "49.8 mm");
  EXPECT_EQ(row("distance")["simulation"], "18.9 mm");
  EXPECT_EQ(row("distance")["baseline"], "n/a");  // a figure that is missing is said so
  EXPECT_EQ(row("backward slips")["simulation"], "2");
  EXPECT_EQ(row("largest motor torque")["plan"], "1.20 N·m");
  EXPECT_EQ(row("largest share of frames at the torque limit")["plan"], "25.0 %");
  EXPECT_EQ(skinbot::pipeline::runMotionReportData({{"error", "NaN at frame 3"}})["error"],
            "NaN at frame 3");
}
