// [[variant]] scenarios end to end (src/pipeline/variants.cpp, src/pipeline/compare.cpp): two
// simulated variants and a failed one into one run directory with comparison.pdf/.mp4, the
// failed variant's error in the report, `expect = "infeasible"`, a bad variant key refused
// before anything is written, and `skinbot compare` over two earlier run directories.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "pipeline/cli_short_names.h"
#include "pipeline/cli_util.h"

namespace fs = std::filesystem;

namespace {

std::string sh(const std::string& c) { return skinbot::test::shellOutput(c); }

/// A tiny scenario: the beetle's front-left ankle servo driven to 0.5 rad in 0.02 s, the torso
/// held, no contact, a coarse skin, 4 steps, 160 x 96 video at 100 fps (5 frames).
std::string tinyScenario(const std::string& variants) {
  return "[scenario]\nname = \"tiny\"\nrobot = \"beetle\"\n[motion]\ngait = \"stand\"\n"
         "timestep_s = 0.005\n[simulation]\nduration_s = 0.02\ndrive = \"servo\"\n"
         "targets = \"t.csv\"\nskin_vertices = 400\nfixed_root = true\ncontact = false\n"
         "[output]\nwidth_px = 160\nheight_px = 96\nfps = 100\nreport = false\n" +
         variants;
}

void writeTargets(const fs::path& d) {
  write(d / "t.csv", "time_s,front_left_ankle\n0,0\n0.02,0.5\n");
}

int pdfPages(const fs::path& pdf) {
  const std::string info = sh("pdfinfo '" + pdf.string() + "'");
  const auto at = info.find("Pages:");
  return at == std::string::npos ? -1 : std::stoi(info.substr(at + 6));
}

/// "W H FRAMES" of the first video stream.
std::string probe(const fs::path& mp4) {
  return sh(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=width,height,nb_read_frames -of csv=p=0:s=x '" +
      mp4.string() + "'");
}

}  // namespace

TEST(Variants, TwoVariantsAndAFailedOneGiveTheComparisonThenCompareRereadsThem) {
  const fs::path d = skinbot::test::freshCliDir("variants");
  writeTargets(d);
  fs::create_directories(d / "broken");
  write(d / "broken/robot.toml", "[robot]\nname = \"broken\"\n");  // no body, no skeleton
  write(d / "s.toml", tinyScenario("[[variant]]\nname = \"soft\"\n"
                                   "simulation.youngs_modulus_pa = 1e6\n"
                                   "[[variant]]\nname = \"stiff\"\n"
                                   "simulation.youngs_modulus_pa = 9e7\n"
                                   "[[variant]]\nname = \"broken\"\nexpect = \"infeasible\"\n"
                                   "scenario.robot = \"broken/robot.toml\"\n"));
  const Result r = run("run " + (d / "s.toml").string() + " --out " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f :
       {"soft/frames.csv", "soft/targets.csv", "soft/snapshots.csv", "soft/video/simulation.mp4",
        "stiff/summary.json", "broken/error.txt", "variants.json", "comparison.pdf",
        "comparison.mp4", "comparison/soft_max.png", "comparison/stiff_min.png"})
    EXPECT_TRUE(fs::exists(d / "out" / f)) << f;
  const auto v = nlohmann::json::parse(skinbot::test::readText(d / "out/variants.json"));
  ASSERT_EQ(v["variants"].size(), 3u);
  EXPECT_TRUE(v["variants"][0]["error"].is_null());
  EXPECT_TRUE(v["variants"][2]["error"].is_string());
  EXPECT_TRUE(v["variants"][2]["expectation_met"].get<bool>());
  // The modulus override reached the simulation.
  const auto stiff = nlohmann::json::parse(skinbot::test::readText(d / "out/stiff/summary.json"));
  EXPECT_DOUBLE_EQ(stiff["youngs_modulus_pa"].get<double>(), 9e7);
  EXPECT_TRUE(stiff["fixed_root"].get<bool>());
  // fixed_root: the root pose of every step is the rest pose (frames.csv columns 1-7).
  {
    std::istringstream rows(skinbot::test::readText(d / "out/soft/frames.csv"));
    std::string line, first;
    std::getline(rows, line);  // header
    int n = 0;
    while (std::getline(rows, line)) {
      const std::string root = line.substr(line.find(','));
      std::string pose;
      std::istringstream cells(root.substr(1));
      for (int k = 0; k < 7 && std::getline(cells, pose, ','); ++k)
        first += n == 0 ? pose + "," : "";
      std::string again;
      std::istringstream c2(root.substr(1));
      for (int k = 0; k < 7 && std::getline(c2, pose, ','); ++k) again += pose + ",";
      EXPECT_EQ(again, first) << "step " << n;
      ++n;
    }
    EXPECT_EQ(n, 4);
  }
  // The stiffer skin lets the ankle turn less (frames.csv of both, via comparison.json).
  const auto c = nlohmann::json::parse(skinbot::test::readText(d / "out/comparison.json"));
  EXPECT_EQ(c["joint"], "front_left_ankle");
  EXPECT_GT(c["runs"][0]["reached_max_deg"].get<double>(),
            c["runs"][1]["reached_max_deg"].get<double>());
  EXPECT_GE(pdfPages(d / "out/comparison.pdf"), 2);
  const std::string text = sh("pdftotext '" + (d / "out/comparison.pdf").string() + "' -");
  EXPECT_NE(text.find("Failed runs"), std::string::npos) << text;
  EXPECT_NE(text.find("broken"), std::string::npos);
  EXPECT_NE(text.find("robot.toml"), std::string::npos) << "the error names the file";
  EXPECT_NE(text.find("stiff"), std::string::npos);
  // 3 panels of 160 x (96 + label band) side by side, one frame per simulation video frame.
  const std::string one = probe(d / "out/soft/video/simulation.mp4");
  const std::string cmp = probe(d / "out/comparison.mp4");
  const std::string frames_one = one.substr(one.rfind('x') + 1);
  EXPECT_EQ(cmp.substr(cmp.rfind('x') + 1), frames_one) << one << " vs " << cmp;
  EXPECT_EQ(cmp.substr(0, cmp.find('x')), std::to_string(3 * 160 + 2 * 8)) << cmp;

  // skinbot compare over two of the run directories.
  const Result rc = run("compare " + (d / "out/soft").string() + " " + (d / "out/stiff").string() +
                        " --out " + (d / "cmp").string());
  ASSERT_EQ(rc.code, 0) << rc.output;
  EXPECT_GE(pdfPages(d / "cmp/comparison.pdf"), 2);
  const std::string cmp2 = probe(d / "cmp/comparison.mp4");
  EXPECT_EQ(cmp2.substr(0, cmp2.find('x')), std::to_string(2 * 160 + 8)) << cmp2;
  EXPECT_EQ(cmp2.substr(cmp2.rfind('x') + 1), frames_one);
  EXPECT_EQ(run("compare " + (d / "nowhere").string() + " --out " + (d / "cmp2").string()).code, 2);
}

TEST(Variants, BadVariantKeyExits2NamingVariantAndKeyAndWritesNothing) {
  const fs::path d = skinbot::test::freshCliDir("variants_bad");
  writeTargets(d);
  write(d / "s.toml",
        tinyScenario("[[variant]]\nname = \"ok\"\n"
                     "[[variant]]\nname = \"typo\"\nsimulation.youngs_modulus = 1e6\n"));
  const Result r = run("run " + (d / "s.toml").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("variant 'typo'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("youngs_modulus"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out"));
  // A missing name and a repeated one are refused too.
  write(d / "s2.toml", tinyScenario("[[variant]]\nsimulation.gravity = false\n"));
  EXPECT_EQ(run("run " + (d / "s2.toml").string() + " --out " + (d / "out").string()).code, 2);
  write(d / "s3.toml", tinyScenario("[[variant]]\nname = \"a\"\n[[variant]]\nname = \"a\"\n"));
  const Result r3 = run("simulate " + (d / "s3.toml").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r3.code, 2);
  EXPECT_NE(r3.output.find("used by two variants"), std::string::npos) << r3.output;
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(Variants, AFailedVariantWithoutExpectExits1AndKeepsItsError) {
  const fs::path d = skinbot::test::freshCliDir("variants_unmet");
  writeTargets(d);
  fs::create_directories(d / "broken");
  write(d / "broken/robot.toml", "[robot]\nname = \"broken\"\n");
  write(d / "s.toml", tinyScenario("[[variant]]\nname = \"broken\"\n"
                                   "scenario.robot = \"broken/robot.toml\"\n"));
  const Result r = run("run " + (d / "s.toml").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("broken failed"), std::string::npos) << r.output;
  EXPECT_FALSE(skinbot::test::readText(d / "out/broken/error.txt").empty());
  EXPECT_TRUE(fs::exists(d / "out/comparison.pdf"));
  EXPECT_FALSE(fs::exists(d / "out/comparison.mp4")) << "no variant has a video";
}
