// `skinbot run` end to end (src/pipeline/run_scenario.cpp): the run directory, determinism,
// and bad input (exit 2, the key named, nothing written).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "pipeline/cli_short_names.h"
#include "pipeline/cli_util.h"

namespace fs = std::filesystem;

namespace {

std::string shell(const std::string& cmd) { return skinbot::test::shellOutput(cmd); }
using skinbot::test::smallRunScenario;

}  // namespace

TEST(Cli, RunWritesACompleteRunDirectory) {
  const fs::path d = freshDir("run");
  write(d / "s.toml", smallRunScenario("beetle", "", "skin_vertices = 3000\n"));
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
  // The run's one skin is the design's, at the scenario's [design] skin_vertices = 3000 (the
  // beetle's glue count, 140 in the seed paper, hardly depends on the resolution).
  EXPECT_NEAR(s["skin_vertices"].get<double>(), 3000, 0.05 * 3000);
  EXPECT_EQ(s["skin_vertices"], s["design"]["skin_vertices"]);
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
  // One skin mass everywhere: the tetrahedral shell's, at the top and in the design section,
  // and no estimate beside it in the report.
  EXPECT_DOUBLE_EQ(s["skin_mass_kg"].get<double>(), s["design"]["skin_mass_kg"].get<double>());
  EXPECT_DOUBLE_EQ(s["mass_breakdown_kg"]["skin"].get<double>(), s["skin_mass_kg"].get<double>());
  EXPECT_EQ(text.find("skin (estimate)"), std::string::npos) << "the report shows an estimated mass";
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
  // At 3000 skin vertices (as RunWritesACompleteRunDirectory): the renders' determinism does
  // not depend on the resolution, and two designs at the robot's 14,152 cost 13 s CPU each.
  write(d / "s.toml", smallRunScenario("beetle", "video = false\nreport = false\n",
                                    "enabled = false\nskin_vertices = 3000\n"));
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
  std::string s = smallRunScenario("beetle");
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
  write(d / "typo.toml", smallRunScenario("beetle", "widht_px = 3\n"));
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
  write(d / "s.toml", smallRunScenario((robot_dir / "robot.toml").string()));
  r = run("run " + (d / "s.toml").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("no_such_body.obj"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out"));
}
