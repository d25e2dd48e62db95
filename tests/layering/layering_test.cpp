// The layer order of src/layers.txt holds in the sources: no file under src/<layer>/ includes a
// header of a layer above it (or beside it). src/CMakeLists.txt links the layer libraries from
// the same table; this test catches what linking cannot (an upward include of a header-only
// type, or a call into a layer a shared library happens to reach). docs/architecture.md says
// how to try it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

/// The layer table: layers bottom to top, and for each the layers it may use (what it names in
/// layers.txt, and everything those may use).
struct LayerTable {
  std::vector<std::string> order;
  std::map<std::string, std::set<std::string>> may_use;
  std::vector<std::string> problems;  ///< "layers.txt:LINE: what is wrong"
};

/// Reads a layers.txt: one line per layer, "name dep dep ...", '#' starts a comment; a layer may
/// only name layers of earlier lines (so the table has no cycles).
LayerTable readLayerTable(const fs::path& file) {
  LayerTable t;
  std::ifstream in(file);
  if (!in) {
    t.problems.push_back(file.string() + ": cannot be read");
    return t;
  }
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    std::string layer, dep;
    if (!(words >> layer)) continue;
    const std::string at = file.filename().string() + ":" + std::to_string(n) + ": ";
    if (t.may_use.count(layer)) t.problems.push_back(at + "layer '" + layer + "' listed twice");
    std::set<std::string> use;
    while (words >> dep) {
      const auto d = t.may_use.find(dep);
      if (d == t.may_use.end()) {
        t.problems.push_back(at + "layer '" + layer + "' builds on '" + dep +
                             "', which is not a layer of an earlier line");
        continue;
      }
      use.insert(dep);
      use.insert(d->second.begin(), d->second.end());
    }
    t.order.push_back(layer);
    t.may_use[layer] = use;
  }
  return t;
}

/// "a, b, c" (or "nothing").
std::string joined(const std::set<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "nothing" : s;
}

/// Every quoted include under src_dir/<layer>/ that the table forbids, as
/// "src/LAYER/FILE:LINE: #include "X": why". Quoted includes must be "<layer>/..." (a relative
/// include would slip past the check).
std::vector<std::string> upwardIncludes(const fs::path& src_dir, const LayerTable& table) {
  static const std::regex kInclude(R"(^\s*#\s*include\s*"([^"]*)\")");
  static const std::regex kSourceFile(R"(\.(h|hpp|cpp|cc|inl|in))");
  std::vector<std::string> found;
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(src_dir))
    if (e.is_regular_file() && std::regex_match(e.path().extension().string(), kSourceFile))
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    const fs::path rel = fs::relative(f, src_dir);
    const std::string layer = rel.begin()->string();
    const auto allowed = table.may_use.find(layer);
    if (allowed == table.may_use.end() || std::distance(rel.begin(), rel.end()) < 2)
      continue;  // not inside a layer folder (src/CMakeLists.txt, src/layers.txt)
    std::ifstream in(f);
    std::string line;
    std::smatch m;
    for (int n = 1; std::getline(in, line); ++n) {
      if (!std::regex_search(line, m, kInclude)) continue;
      const std::string inc = m[1];
      const std::string target = inc.substr(0, inc.find('/'));
      const std::string at =
          "src/" + rel.generic_string() + ":" + std::to_string(n) + ": #include \"" + inc + "\": ";
      if (inc.find('/') == std::string::npos || inc.find("..") != std::string::npos ||
          !table.may_use.count(target))
        found.push_back(at + "not of the form \"<layer>/<file>\" (layers: src/layers.txt)");
      else if (target != layer && !allowed->second.count(target))
        found.push_back(at + layer + " may include only " + joined(allowed->second) +
                        " (src/layers.txt); " + target + " is not below " + layer);
    }
  }
  return found;
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

const fs::path kSrc = fs::path(SKINBOT_SOURCE_DIR) / "src";

}  // namespace

TEST(Layering, LayersTxtIsAnOrderNamingEverySourceFolder) {
  const LayerTable t = readLayerTable(kSrc / "layers.txt");
  for (const auto& p : t.problems) ADD_FAILURE() << p;
  ASSERT_GE(t.order.size(), 2u);
  EXPECT_EQ(t.order.front(), "core");
  EXPECT_EQ(t.order.back(), "cli");
  EXPECT_TRUE(t.may_use.at("core").empty());
  // Every folder under src/ is a layer and every layer a folder (an unlisted folder would be
  // neither built nor checked).
  std::set<std::string> folders;
  for (const auto& e : fs::directory_iterator(kSrc))
    if (e.is_directory()) folders.insert(e.path().filename().string());
  const std::set<std::string> layers(t.order.begin(), t.order.end());
  EXPECT_EQ(folders, layers) << "src/ folders: " << joined(folders)
                             << "\nlayers.txt: " << joined(layers);
  // The report layer draws and writes files without knowing robots: design sits beside it.
  EXPECT_FALSE(t.may_use.at("report").count("design"));
  EXPECT_FALSE(t.may_use.at("design").count("report"));
  for (const auto& l : t.order)
    if (l != "cli") EXPECT_TRUE(t.may_use.at("pipeline").count(l) || l == "pipeline") << l;
}

TEST(Layering, NoSourceIncludesAHigherLayer) {
  const LayerTable t = readLayerTable(kSrc / "layers.txt");
  ASSERT_TRUE(t.problems.empty()) << t.problems.front();
  const std::vector<std::string> bad = upwardIncludes(kSrc, t);
  std::string all;
  for (const auto& b : bad) all += "\n  " + b;
  EXPECT_TRUE(bad.empty()) << bad.size() << " include(s) break the layer order:" << all;
}

// The check itself, on a tree made here: it must name the file, the line and the include.
TEST(Layering, AnUpwardIncludeIsNamedWithFileLineAndInclude) {
  const fs::path d =
      fs::temp_directory_path() / ("skinbot_layering_check_" + std::to_string(::getpid()));
  fs::remove_all(d);
  write(d / "layers.txt", "# test\ncore\nmesh core\ndraw mesh\nrobot mesh\napp draw robot\n");
  write(d / "core/a.h", "#pragma once\n#include <vector>\n");
  write(d / "mesh/m.h", "#pragma once\n#include \"core/a.h\"\n");
  write(d / "robot/r.h", "#include \"mesh/m.h\"\n");
  write(d / "draw/d.cpp", "#include \"mesh/m.h\"\n// comment\n  #  include \"robot/r.h\"\n");
  write(d / "app/main.cpp",
        "#include \"draw/x.h\"\n#include \"robot/r.h\"\n#include \"core/a.h\"\n");
  write(d / "mesh/n.cpp", "#include \"m.h\"\n#include \"../core/a.h\"\n");
  const LayerTable t = readLayerTable(d / "layers.txt");
  ASSERT_TRUE(t.problems.empty());
  EXPECT_EQ(t.may_use.at("app"), (std::set<std::string>{"core", "mesh", "draw", "robot"}));
  const std::vector<std::string> bad = upwardIncludes(d, t);
  ASSERT_EQ(bad.size(), 3u) << (bad.empty() ? "" : bad.front());
  EXPECT_EQ(bad[0],
            "src/draw/d.cpp:3: #include \"robot/r.h\": draw may include only core, mesh "
            "(src/layers.txt); robot is not below draw");
  EXPECT_NE(bad[1].find("src/mesh/n.cpp:1: #include \"m.h\": not of the form"), std::string::npos)
      << bad[1];
  EXPECT_NE(bad[2].find("src/mesh/n.cpp:2: #include \"../core/a.h\""), std::string::npos) << bad[2];
  fs::remove_all(d);
}

TEST(Layering, ATableNamingALaterLayerIsRejected) {
  const fs::path d =
      fs::temp_directory_path() / ("skinbot_layering_table_" + std::to_string(::getpid()));
  fs::remove_all(d);
  write(d / "layers.txt", "core\nmesh core physics\nphysics mesh\nmesh core\n");
  const LayerTable t = readLayerTable(d / "layers.txt");
  ASSERT_EQ(t.problems.size(), 2u);
  EXPECT_EQ(t.problems[0],
            "layers.txt:2: layer 'mesh' builds on 'physics', which is not a layer of an earlier "
            "line");
  EXPECT_EQ(t.problems[1], "layers.txt:4: layer 'mesh' listed twice");
  fs::remove_all(d);
}
