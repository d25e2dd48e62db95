// skinbot plan end to end on a small trot: the space-time plan, the kinematic-only baseline,
// both checked in the full simulation, the servo program and sketch, summary, report, video.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "pipeline/cli_util.h"
#include "pipeline/tiny_trot.h"

namespace fs = std::filesystem;

namespace {

const std::string kTrot = skinbot::test::tinyTrotScenario();

}  // namespace

TEST(PlanCommand, PlansChecksAndWritesEverything) {
  const fs::path d = skinbot::test::freshCliDir("plan_tiny");
  std::ofstream(d / "s.toml") << kTrot;
  const auto r = skinbot::test::runSkinbot("plan " + (d / "s.toml").string() + " --out " +
                                           (d / "out").string());
  // Exit 0 for a feasible plan, 1 for "no feasible plan" (with everything written).
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.output;
  const fs::path out = d / "out";
  for (const char* f :
       {"summary.json", "report.pdf", "plan/plan.csv", "plan/baseline_plan.csv",
        "plan/simulation.csv", "plan/baseline_simulation.csv", "servo/servo_program.csv",
        "servo/servo_program.json", "servo/beetle_gait/beetle_gait.ino",
        "video/plan_simulation.mp4", "log.txt"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  std::ifstream in(out / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s["frames"], 21);
  EXPECT_EQ(s["spacetime_status"], "Solve_Succeeded");
  EXPECT_GT(s["spacetime_iterations"].get<int>(), 0);
  EXPECT_LT(s["max_constraint_violation"].get<double>(), 1e-5);
  for (const char* obj : {"plan", "simulation", "baseline"}) {
    ASSERT_TRUE(s.contains(obj)) << obj;
    for (const char* k : {"distance_m", "speed_m_s", "torque_max_nm", "saturated_fraction",
                          "cop_margin_min_m", "cop_outside_frames", "unscheduled_contact_frames",
                          "backward_slips", "root_roll_range_deg", "root_pitch_range_deg"})
      EXPECT_TRUE(s[obj].contains(k)) << obj << "." << k;
    EXPECT_EQ(s[obj]["torque_max_nm"].size(), 12u) << obj << ": one entry per motor";
  }
  // The plan keeps its own COP inside its support polygon and its motors within the limit.
  EXPECT_EQ(s["plan"]["cop_outside_frames"], 0);
  for (const auto& [joint, tau] : s["plan"]["torque_max_nm"].items())
    EXPECT_LE(tau.get<double>(), 1.96 + 1e-6) << joint;
  // The simulation ran every frame, and its torques never exceed the servo limit.
  EXPECT_TRUE(s["simulation"]["failure"].is_null()) << s["simulation"]["failure"];
  EXPECT_EQ(s["simulation"]["frames"], 21);
  for (const auto& [joint, tau] : s["simulation"]["torque_max_nm"].items())
    EXPECT_LE(tau.get<double>(), 1.96 + 1e-6) << joint;
  // The servo program plays the 0.2 s cycle at 50 Hz (periodic: no repeated end frame).
  EXPECT_EQ(s["servo_program"]["frames"], 10);
  // The alternation: round 0 (skin as static mass) and one round with the skin's loads, each
  // checked in the simulation; the loads are real (the 1 MPa skin resists the joints).
  EXPECT_EQ(s["skin_model"], "full");
  ASSERT_EQ(s["rounds"], 2);
  const auto& rounds = s["alternation"]["rounds"];
  ASSERT_EQ(rounds.size(), 2u);
  EXPECT_EQ(rounds[0]["max_skin_torque_nm"].get<double>(), 0.0);
  EXPECT_GT(rounds[1]["max_skin_torque_nm"].get<double>(), 0.05);
  EXPECT_GT(rounds[1]["max_joint_change_deg"].get<double>(), 0.0);
  EXPECT_EQ(rounds[1]["simulation"]["frames"], 21);
  EXPECT_EQ(rounds[1]["simulation"]["distance_m"], s["simulation"]["distance_m"]);
  EXPECT_FALSE(s["alternation"]["stop_reason"].get<std::string>().empty());
  // The frame-by-frame pass ran in round 0 (its loads feed round 1) and is timed.
  ASSERT_TRUE(rounds[0].contains("frame_by_frame"));
  EXPECT_GT(rounds[0]["frame_by_frame"]["frames_done"].get<int>(), 0);
  ASSERT_TRUE(s["per_frame_optimization_s"].is_number());
  EXPECT_GT(s["per_frame_optimization_s"].get<double>(), 0.0);
  for (const char* k : {"assembly", "factorization", "condensation_solves", "qp_rounds"})
    EXPECT_TRUE(s["per_frame_breakdown_s"].contains(k)) << k;
  EXPECT_GE(s["frame_qp_rounds_max"].get<int>(), 1);
  // Feasibility: the verdict, the exit code and the binding constraints agree.
  ASSERT_TRUE(s["feasible"].is_boolean());
  EXPECT_EQ(r.code, s["feasible"].get<bool>() ? 0 : 1);
  EXPECT_EQ(s["binding_constraints"].empty(), s["feasible"].get<bool>());
  for (const auto& b : s["binding_constraints"]) {
    EXPECT_FALSE(b["kind"].get<std::string>().empty());
    EXPECT_FALSE(b["detail"].get<std::string>().empty());
    EXPECT_FALSE(b["relax"].get<std::string>().empty());
  }
}

TEST(PlanCommand, BadMotionInputExitsTwoNamingTheKeyAndWritesNothing) {
  const fs::path d = skinbot::test::freshCliDir("plan_bad");
  std::string sc = kTrot;
  sc.replace(sc.find("speed_m_s = 0.05"), 16, "speed_m_s = -1.0");
  std::ofstream(d / "s.toml") << sc;
  const auto r = skinbot::test::runSkinbot("plan " + (d / "s.toml").string() + " --out " +
                                           (d / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("speed_m_s"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(PlanCommand, UnknownSkinModelExitsTwoNamingTheKey) {
  const fs::path d = skinbot::test::freshCliDir("plan_bad_skin");
  std::string sc = kTrot;
  sc.replace(sc.find("rounds_max = 1"), 14, "skin_model = \"rubber\"");
  std::ofstream(d / "s.toml") << sc;
  const auto r = skinbot::test::runSkinbot("plan " + (d / "s.toml").string() + " --out " +
                                           (d / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("skin_model"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out"));
}

// Infeasibility is an answer: the beetle trotting with an impossibly weak front-left knee
// motor ([[motor_override]], 0.01 N·m) gets feasible: false naming that motor, exit 1, and
// still writes its summary and report (a 0.1 s cycle, 11 frames: the knee saturates at once).
TEST(PlanCommand, AnImpossiblyWeakMotorIsNamedAsTheBindingConstraint) {
  const fs::path d = skinbot::test::freshCliDir("plan_weak_motor");
  const fs::path src = fs::path(SKINBOT_SOURCE_DIR) / "robots" / "beetle";
  {
    std::ifstream in(src / "robot.toml");
    std::ofstream out(d / "robot.toml");
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("mesh = ", 0) == 0) line = "mesh = \"" + (src / "body.obj").string() + "\"";
      if (line.rfind("shape = ", 0) == 0) line = "shape = \"" + (src / "shape.toml").string() + "\"";
      out << line << "\n";
    }
    out << "[[motor_override]]\njoint = \"front_left_knee\"\ntorque_limit_nm = 0.01\n";
  }
  std::ofstream(d / "s.toml") << R"([scenario]
name = "weak_knee"
robot = "robot.toml"
[motion]
gait = "trot"
speed_m_s = 0.05
cycle_s = 0.1
cycles = 1
step_height_m = 0.02
timestep_s = 0.01
[simulation]
skin_vertices = 1000
[planner]
rounds_max = 0
[output]
video = false
renders = false
width_px = 160
height_px = 120
)";
  const auto r = skinbot::test::runSkinbot("plan " + (d / "s.toml").string() + " --out " +
                                           (d / "out").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("front_left_knee"), std::string::npos) << r.output;
  std::ifstream f(d / "out" / "summary.json");
  ASSERT_TRUE(f.good());
  const auto s = nlohmann::json::parse(f);
  EXPECT_FALSE(s["feasible"].get<bool>());
  bool named = false;
  for (const auto& b : s["binding_constraints"])
    named |= b["kind"] == "motor" && b["name"] == "front_left_knee";
  EXPECT_TRUE(named) << s["binding_constraints"].dump(1);
  EXPECT_TRUE(fs::exists(d / "out" / "report.pdf"));
}
