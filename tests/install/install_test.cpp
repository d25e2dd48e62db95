// The install as a new user meets it (cmake/SkinbotInstall.cmake): `cmake --install` into a
// temporary prefix that is then moved (so nothing can point back at the build or source tree),
// the moved command runs with a bare environment (--help, --version, a small design with its
// PDF report: templates and fonts from the prefix), and the consumer project of the README
// (examples/library) configures, builds and runs against the moved prefix.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "install/install_util.h"

namespace fs = std::filesystem;
using skinbot::install_test::freshDir;
using skinbot::test::readText;
using skinbot::install_test::run;

namespace {

/// A bare environment: no SKINBOT_DATA_DIR, no LD_LIBRARY_PATH, the working directory `cwd`.
std::string bare(const fs::path& cwd, const std::string& cmd) {
  return "cd " + cwd.string() + " && env -i PATH=/usr/bin:/bin HOME=" + cwd.string() +
         " OPENBLAS_NUM_THREADS=1 " + cmd;
}

}  // namespace

TEST(Install, MovedPrefixRunsTheCommandAndBuildsTheReadmeConsumer) {
  const fs::path t = freshDir("prefix");
  const fs::path staged = t / "staged", prefix = t / "moved";
  auto r = run(std::string(SKINBOT_CMAKE) + " --install " SKINBOT_BUILD_DIR " --prefix " +
               staged.string());
  ASSERT_EQ(r.code, 0) << r.output;
  fs::rename(staged, prefix);

  // The exported package: the umbrella library and the command under distinct names.
  const std::string targets = readText(prefix / "lib/cmake/skinbot/skinbotTargets.cmake");
  for (const char* layer : {"core", "io", "design", "pipeline"})
    EXPECT_NE(targets.find(std::string("add_library(skinbot::") + layer + " SHARED IMPORTED)"),
              std::string::npos)
        << layer;
  EXPECT_NE(targets.find("add_executable(skinbot::cli IMPORTED)"), std::string::npos);
  EXPECT_NE(targets.find("add_library(skinbot::skinbot INTERFACE IMPORTED)"), std::string::npos);

  const std::string skinbot = (prefix / "bin/skinbot").string();
  r = run(bare(t, skinbot + " --help"));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("design"), std::string::npos) << r.output;

  r = run(bare(t, skinbot + " --version"));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("skinbot " SKINBOT_VERSION "\n"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("git revision: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("GL renderer: "), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("GL renderer: unavailable"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("data directory: " + (prefix / "share/skinbot").string()),
            std::string::npos)
      << r.output;

  // A built-in robot, the report template and the fonts, all from the moved prefix.
  const fs::path design = t / "design";
  r = run(bare(t, skinbot + " design beetle --skin-vertices 1500 --no-fabrication --out " +
                      design.string()));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_GT(fs::file_size(design / "report.pdf"), 10000u);
  EXPECT_TRUE(fs::exists(design / "robot/meshes/torso.stl"));
  EXPECT_TRUE(fs::exists(design / "robot/meshes/torso_bracing.stl"));
  r = run("/usr/bin/python3 " SKINBOT_SOURCE_DIR "/docs/schemas/validate_summary.py design " +
          (design / "summary.json").string());
  EXPECT_EQ(r.code, 0) << r.output;
  // The designed URDF (parts, bracing units and servos as meshes) parses with urdfdom.
  r = run(std::string(SKINBOT_CHECK_URDF) + " " + (design / "robot/beetle.urdf").string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("root Link: torso has 4 child(ren)"), std::string::npos) << r.output;

  // The README's consumer project, built against the moved prefix.
  const fs::path src = fs::path(SKINBOT_SOURCE_DIR) / "examples/library";
  const fs::path build = t / "consumer";
  r = run(bare(t, std::string(SKINBOT_CMAKE) + " -S " + src.string() + " -B " + build.string() +
                      " -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=" SKINBOT_CXX_COMPILER
                      " -DCMAKE_PREFIX_PATH=" +
                      prefix.string()));
  ASSERT_EQ(r.code, 0) << r.output;
  r = run(bare(t, std::string(SKINBOT_CMAKE) + " --build " + build.string()));
  ASSERT_EQ(r.code, 0) << r.output;
  r = run(bare(t, (build / "body_size").string()));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(
      r.output.find("body: " + (prefix / "share/skinbot/robots/beetle/body.obj").string() + ": "),
      std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("font: " + (prefix / "share/skinbot/fonts/DejaVuSans.ttf").string()),
            std::string::npos)
      << r.output;
  std::printf("[install] %s", r.output.c_str());
  fs::remove_all(t);
}

TEST(Install, ReadmeQuotesTheConsumerProjectVerbatim) {
  const std::string readme = readText(fs::path(SKINBOT_SOURCE_DIR) / "README.md");
  for (const char* f : {"examples/library/CMakeLists.txt", "examples/library/body_size.cpp"}) {
    const std::string text = readText(fs::path(SKINBOT_SOURCE_DIR) / f);
    ASSERT_FALSE(text.empty()) << f;
    EXPECT_NE(readme.find(text), std::string::npos)
        << "README.md does not quote " << f << " as it is (section \"Use as a library\")";
  }
}
