// End-to-end tests of the skinbot command: exit codes, run directory, bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pipeline/cli_util.h"

namespace fs = std::filesystem;

namespace {

using Result = skinbot::test::CliResult;
Result run(const std::string& args) { return skinbot::test::runSkinbot(args); }

std::string shell(const std::string& cmd) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  pclose(p);
  return out;
}

fs::path freshDir(const std::string& name) { return skinbot::test::freshCliDir(name); }

void write(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }

/// A small beetle scenario (low resolution, 2 s video) so the test stays quick; the design
/// stage is off unless `design` says otherwise (its own end-to-end tests are in
/// design_cli_test).
std::string smallScenario(const std::string& robot, const std::string& extra_output = "",
                          const std::string& design = "enabled = false\n") {
  return "[scenario]\nname = \"small\"\nrobot = \"" + robot +
         "\"\n[motion]\ngait = \"walk\"\nspeed_m_s = 0.05\n[output]\nwidth_px = 320\nheight_px = "
         "180\n"
         "video_s = 2.0\nfps = 15\n" +
         extra_output + "[design]\n" + design;
}

}  // namespace

TEST(Cli, HelpAndUnknownCommand) {
  Result r = run("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("run"), std::string::npos);
  EXPECT_NE(r.output.find("imgdiff"), std::string::npos);
  EXPECT_EQ(run("run --help").code, 0);
  EXPECT_EQ(run("frobnicate").code, 2);
}

TEST(Cli, RunWritesACompleteRunDirectory) {
  const fs::path d = freshDir("run");
  write(d / "s.toml", smallScenario("beetle", "", "skin_vertices = 3000\n"));
  const fs::path out = d / "out";
  const Result r = run("run " + (d / "s.toml").string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  // The design stage ran: parts, molds and the BOM, with the clearance kept.
  for (const char* f : {"parts/bom.csv", "parts/torso.stl", "skin/skin_torso_front.stl",
                        "skin/mold_torso_front_half_a.stl", "robot/skin.msh"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  for (const char* f : {"summary.json", "report.pdf", "renders/front.png", "renders/side.png",
                        "renders/top.png", "renders/perspective.png", "video/turntable.mp4",
                        "robot/beetle.urdf", "robot/body.stl", "log.txt", "scenario.toml"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos)
        << "left a temporary " << e.path();

  std::ifstream in(out / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s["robot"], "beetle");
  EXPECT_EQ(s["joints"], 12);
  EXPECT_NEAR(s["weight_kg"].get<double>(), 3.9, 1e-6);
  // The tetrahedral skin near the seed paper's counts (beetle: 14,152 vertices, 140 glue).
  EXPECT_NEAR(s["skin_vertices"].get<double>(), 14152, 0.05 * 14152);
  EXPECT_NEAR(s["glue_vertices"].get<double>(), 140, 0.2 * 140);
  EXPECT_EQ(s["inverted_tets"], 0);
  EXPECT_TRUE(s["per_frame_optimization_s"].is_null()) << "no motion stage yet: must not be faked";
  ASSERT_TRUE(s.contains("design"));
  EXPECT_TRUE(s["design"]["clearance_ok"].get<bool>());
  EXPECT_GT(s["design"]["glue_vertices"].get<int>(), 0);
  EXPECT_EQ(s["design"]["skin_pieces"].get<int>(), 6);
  EXPECT_NE(std::find(s["stages_run"].begin(), s["stages_run"].end(), "design"),
            s["stages_run"].end());
  EXPECT_TRUE(fs::exists(out / "robot/skin.vtk"));
  EXPECT_FALSE(s["gl_renderer"].get<std::string>().empty());
  EXPECT_GT(s["body_surface_vertices"].get<int>(), 1000);

  // PDF: at least two pages, the summary table text is extractable.
  const std::string info = shell("pdfinfo " + (out / "report.pdf").string());
  const auto pages = info.find("Pages:");
  ASSERT_NE(pages, std::string::npos) << info;
  EXPECT_GE(std::stoi(info.substr(pages + 6)), 2);
  const std::string text = shell("pdftotext -layout " + (out / "report.pdf").string() + " -");
  EXPECT_NE(text.find("beetle"), std::string::npos);
  EXPECT_NE(text.find("3.9"), std::string::npos) << "weight in the summary table";
  EXPECT_NE(text.find("12"), std::string::npos) << "motor joints in the summary table";
  EXPECT_NE(text.find(std::to_string(s["skin_vertices"].get<int>())), std::string::npos)
      << "skin vertices in the table";

  // Video: H.264, the requested size and frame count.
  const std::string probe = shell(
      "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
      "stream=codec_name,width,height,nb_read_frames,pix_fmt -of default=nw=1 " +
      (out / "video/turntable.mp4").string());
  EXPECT_NE(probe.find("codec_name=h264"), std::string::npos) << probe;
  EXPECT_NE(probe.find("width=320"), std::string::npos) << probe;
  EXPECT_NE(probe.find("nb_read_frames=30"), std::string::npos) << probe;
  EXPECT_NE(probe.find("pix_fmt=yuv420p"), std::string::npos) << probe;
}

TEST(Cli, SameInputGivesIdenticalRenders) {
  const fs::path d = freshDir("determinism");
  write(d / "s.toml", smallScenario("beetle", "video = false\nreport = false\n"));
  ASSERT_EQ(run("run " + (d / "s.toml").string() + " --out " + (d / "a").string()).code, 0);
  ASSERT_EQ(run("run " + (d / "s.toml").string() + " --out " + (d / "b").string()).code, 0);
  for (const char* v : {"front", "side", "top", "perspective"}) {
    const std::string a = (d / "a/renders" / (std::string(v) + ".png")).string();
    const std::string b = (d / "b/renders" / (std::string(v) + ".png")).string();
    EXPECT_EQ(shell("cmp " + a + " " + b), "") << v << " differs between runs";
  }
}

TEST(Cli, WrongTypedKeyExitsTwoNamesTheKeyAndWritesNothing) {
  const fs::path d = freshDir("badkey");
  std::string s = smallScenario("beetle");
  s.replace(s.find("speed_m_s = 0.05"), 16, "speed_m_s = \"fast\"");
  write(d / "s.toml", s);
  const Result r = run("run " + (d / "s.toml").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("motion.speed_m_s"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("expected a number"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(Cli, UnknownKeyAndMissingMeshExitTwoAndWriteNothing) {
  const fs::path d = freshDir("missing");
  write(d / "typo.toml", smallScenario("beetle", "widht_px = 3\n"));
  Result r = run("run " + (d / "typo.toml").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("output.widht_px"), std::string::npos) << r.output;

  // A robot whose body mesh file does not exist.
  const fs::path robot_dir = d / "robot";
  fs::create_directories(robot_dir);
  std::ifstream in(fs::path(SKINBOT_SOURCE_DIR) / "robots/beetle/robot.toml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string robot = ss.str();
  robot.replace(robot.find("mesh = \"body.obj\""), 17, "mesh = \"no_such_body.obj\"");
  robot.replace(robot.find("shape = \"shape.toml\"\n"), 21, "");
  write(robot_dir / "robot.toml", robot);
  write(d / "s.toml", smallScenario((robot_dir / "robot.toml").string()));
  r = run("run " + (d / "s.toml").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("no_such_body.obj"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(Cli, CheckMeshAndShapeCommands) {
  const fs::path d = freshDir("mesh");
  Result r =
      run("check-mesh " + (fs::path(SKINBOT_SOURCE_DIR) / "robots/beetle/body.obj").string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("watertight"), std::string::npos);
  write(d / "open.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  r = run("check-mesh " + (d / "open.obj").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("open boundary of 3 edges"), std::string::npos) << r.output;
  r = run("shape beetle --out " + (d / "b.obj").string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(d / "b.obj"));
}

TEST(Cli, ImgdiffExitCodes) {
  const fs::path d = freshDir("imgdiff");
  write(d / "s.toml", smallScenario("beetle", "video = false\nreport = false\n"));
  ASSERT_EQ(run("run " + (d / "s.toml").string() + " --out " + (d / "a").string()).code, 0);
  const std::string png = (d / "a/renders/front.png").string();
  EXPECT_EQ(run("imgdiff " + png + " " + png).code, 0);
  EXPECT_EQ(run("imgdiff " + png + " " + (d / "missing.png").string()).code, 2);
  EXPECT_EQ(run("imgdiff " + png + " " + (d / "a/renders/top.png").string() + " --out " +
                (d / "diff").string())
                .code,
            1);
  EXPECT_TRUE(fs::exists(d / "diff/diff.png"));
  EXPECT_TRUE(fs::exists(d / "diff/index.html"));
  EXPECT_EQ(run("imgdiff " + png + " " + png + " --tolerance bogus").code, 2);
}

TEST(Cli, UrdfCommandWritesTheSkeleton) {
  const fs::path d = freshDir("urdf");
  const Result r = run("urdf lizard --out " + (d / "lizard.urdf").string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(d / "lizard.urdf");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string u = ss.str();
  size_t joints = 0;
  for (size_t p = u.find("<joint "); p != std::string::npos; p = u.find("<joint ", p + 1)) ++joints;
  EXPECT_EQ(joints, 17u);
}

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
