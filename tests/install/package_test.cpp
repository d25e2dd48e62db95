// The Debian package (cmake/SkinbotInstall.cmake, `make package`): CPack writes it from the
// build tree into a temporary directory; dpkg-deb reads back its contents (command, every
// layer library, headers, CMake package, report templates, fonts, built-in robots, not the
// third-party cow mesh) and control fields (Depends as Debian package names that dpkg knows),
// and the command unpacked from it runs from wherever it was unpacked.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>

#include "install/install_util.h"

namespace fs = std::filesystem;
using skinbot::install_test::freshDir;
using skinbot::install_test::run;

TEST(Package, DebHoldsCommandLibrariesDataAndDeclaresDebianDependencies) {
  const fs::path t = freshDir("package");
  const auto t0 = std::chrono::steady_clock::now();
  auto r = run(std::string(SKINBOT_CPACK) +
               " -G DEB --config " SKINBOT_BUILD_DIR "/CPackConfig.cmake -B " + t.string());
  const double cpack_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.code, 0) << r.output;
  const fs::path deb = t / ("skinbot_" SKINBOT_VERSION "_amd64.deb");
  ASSERT_TRUE(fs::exists(deb)) << r.output;
  std::printf("[package] cpack %.1f s, %s %.1f MB\n", cpack_s, deb.filename().c_str(),
              static_cast<double>(fs::file_size(deb)) / 1e6);

  r = run("dpkg-deb -c " + deb.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string& contents = r.output;
  auto has = [&](const std::string& path) {
    return contents.find(" ./usr/" + path + "\n") != std::string::npos;
  };
  for (const char* p :
       {"bin/skinbot", "include/skinbot/core/data_dir.h", "include/skinbot/core/build_config.h",
        "include/skinbot/io/mesh_io.h", "lib/cmake/skinbot/skinbotConfig.cmake",
        "lib/cmake/skinbot/skinbotConfigVersion.cmake", "lib/cmake/skinbot/skinbotTargets.cmake",
        "share/skinbot/report_templates/design_report.mustache",
        "share/skinbot/report_templates/plan_report.mustache",
        "share/skinbot/report_templates/simulation_report.mustache",
        "share/skinbot/fonts/DejaVuSans.ttf", "share/skinbot/fonts/DejaVuSans-Bold.ttf",
        "share/skinbot/fonts/DejaVuSansMono.ttf", "share/skinbot/robots/beetle/robot.toml",
        "share/skinbot/robots/beetle/body.obj", "share/skinbot/robots/lizard/robot.toml",
        "share/skinbot/robots/monster/robot.toml", "share/doc/skinbot/LICENSE"})
    EXPECT_TRUE(has(p)) << p << " missing from the package:\n" << contents;
  for (const char* layer :
       {"core", "mesh", "physics", "io", "report", "design", "motion", "scenes", "pipeline"})
    EXPECT_TRUE(has(std::string("lib/libskinbot_") + layer + ".so")) << layer;
  EXPECT_EQ(contents.find("cow"), std::string::npos) << "the third-party cow mesh is packaged";

  r = run("dpkg-deb -f " + deb.string() + " Package Version Architecture Depends");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string& control = r.output;
  EXPECT_NE(control.find("Package: skinbot\n"), std::string::npos) << control;
  EXPECT_NE(control.find("Version: " SKINBOT_VERSION "\n"), std::string::npos) << control;
  EXPECT_NE(control.find("Architecture: amd64\n"), std::string::npos) << control;
  const auto dep_at = control.find("Depends: ");
  ASSERT_NE(dep_at, std::string::npos) << control;
  const std::string depends = control.substr(dep_at + 9, control.find('\n', dep_at) - dep_at - 9);
  // Every name is a Debian package dpkg knows (they are installed: the build linked them).
  std::vector<std::string> names;
  const std::regex name_re("(?:^|, )([a-z0-9][a-z0-9+.-]+)");
  for (auto it = std::sregex_iterator(depends.begin(), depends.end(), name_re);
       it != std::sregex_iterator(); ++it)
    names.push_back((*it)[1]);
  std::string query = "dpkg-query -W -f='${Package}\\n'";
  for (const auto& n : names) query += " " + n;
  r = run(query);
  EXPECT_EQ(r.code, 0) << "Depends names a package dpkg does not know: " << depends << "\n"
                       << r.output;
  // Unpacked anywhere, the command finds its libraries and data under the unpacked tree.
  const fs::path root = t / "root";
  r = run("dpkg-deb -x " + deb.string() + " " + root.string());
  ASSERT_EQ(r.code, 0) << r.output;
  r = run("cd " + t.string() + " && env -i PATH=/usr/bin:/bin " +
          (root / "usr/bin/skinbot").string() + " --version");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("data directory: " + (root / "usr/share/skinbot").string()),
            std::string::npos)
      << r.output;

  // Every shared library the packaged binaries need (DT_NEEDED, other than the package's own)
  // comes from a package that Depends names: dpkg -S finds the package of each soname.
  std::string needed_cmd = "for f in " + (root / "usr/bin/skinbot").string() + " " +
                           (root / "usr/lib").string() +
                           "/libskinbot_*.so; do readelf -d $f; done | sed -n "
                           "'s/.*(NEEDED).*\\[\\(.*\\)\\]/\\1/p' | sort -u";
  r = run(needed_cmd);
  ASSERT_EQ(r.code, 0) << r.output;
  std::vector<std::string> sonames;
  {
    std::istringstream in(r.output);
    for (std::string l; std::getline(in, l);)
      if (!l.empty() && l.rfind("libskinbot_", 0) != 0) sonames.push_back(l);
  }
  ASSERT_GE(sonames.size(), 10u) << r.output;
  std::string search = "dpkg -S";
  for (const auto& so : sonames) search += " '*/" + so + "'";
  r = run(search);
  const std::regex owner_re(
      "^([a-z0-9][a-z0-9+.-]+)(?::amd64)?: (/usr)?/lib(64|/x86_64-linux-gnu)?/(\\S+)$");
  for (const auto& so : sonames) {
    bool declared = false;
    std::istringstream in(r.output);
    for (std::string l; std::getline(in, l);) {
      std::smatch m;
      if (!std::regex_match(l, m, owner_re) || fs::path(m[4].str()).filename() != so) continue;
      for (const auto& n : names) declared = declared || n == m[1].str();
    }
    EXPECT_TRUE(declared) << so << " is needed but no package in Depends provides it\nDepends: "
                          << depends << "\ndpkg -S:\n"
                          << r.output;
  }
  fs::remove_all(t);
}
