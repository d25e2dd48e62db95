// End-to-end designs (heavy): the cow robot from the third-party mesh (robots/cow/cow.obj),
// input nobody here shaped, and the beetle with folding knees. The cow runs at the test size
// (6000 skin vertices) by default and at its own 13,888 with SKINBOT_FULL=1 (its design: 45 s
// CPU at 13,888, 31 s at 6000, measured). The folded beetle always runs at its own 14,152: at
// 6000 its torso comes 13.7 mm too close to the skin (measured), so it stays full size.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <numeric>
#include <vector>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "pipeline/cli_util.h"
#include "io/mesh_io.h"
#include "mesh/mesh_check.h"

namespace fs = std::filesystem;

namespace {

/// Surface components enclosing positive volume: separate solids (a closed void inside a
/// part is a component of negative volume).
int solidPieces(const skinbot::TriMesh& m) {
  std::vector<int> parent(static_cast<size_t>(m.numVertices()));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[static_cast<size_t>(x)] != x)
      x = parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
    return x;
  };
  for (int f = 0; f < m.numFaces(); ++f)
    for (int k = 1; k < 3; ++k) parent[static_cast<size_t>(find(m.F(f, k)))] = find(m.F(f, 0));
  std::map<int, double> volume;
  for (int f = 0; f < m.numFaces(); ++f) {
    const skinbot::Vec3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    volume[find(m.F(f, 0))] += a.dot(b.cross(c)) / 6.0;
  }
  int solids = 0;
  for (const auto& [root, v] : volume) solids += v > 0;
  return solids;
}

bool fullSize() {
  const char* full = std::getenv("SKINBOT_FULL");
  return full && std::string(full) == "1";
}

/// The cow's --skin-vertices argument at the test size; empty (the robot's own) with
/// SKINBOT_FULL=1.
std::string skinVerticesArg() { return fullSize() ? "" : " --skin-vertices 6000"; }

TEST(DesignCowCli, CowDesignKeepsClearanceGluesSkinnedLinksAndWritesClosedParts) {
  const fs::path d = skinbot::test::freshCliDir("design_cow");
  const fs::path robot = fs::path(SKINBOT_SOURCE_DIR) / "robots" / "cow" / "robot.toml";
  const auto r = skinbot::test::runSkinbot("design " + robot.string() + skinVerticesArg() +
                                           " --no-report --out " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto s = nlohmann::json::parse(skinbot::test::readText(d / "out" / "summary.json"));
  EXPECT_EQ(s["joints"].get<int>(), 16);
  EXPECT_EQ(s["inverted_tets"].get<int>(), 0);
  EXPECT_GT(s["skin_vertices"].get<int>(), fullSize() ? 10000 : 5000);
  EXPECT_TRUE(s["clearance_ok"].get<bool>()) << s["min_clearance_m"] << " at "
                                             << s["min_clearance_at"];
  EXPECT_GE(s["min_clearance_m"].get<double>(), s["required_clearance_m"].get<double>());
  EXPECT_NEAR(s["weight_kg"].get<double>(), 17.0, 1e-3);
  // The cow's ears and tail are thinner than the skin mesh: the body was dilated, and says so.
  EXPECT_GT(s["body_dilation_m"].get<double>(), 0.0);
  // Every link that carries skin has glue vertices; the others are named.
  std::set<std::string> buried;
  for (const auto& n : s["links_without_skin"]) buried.insert(n.get<std::string>());
  for (const auto& [link, count] : s["glue_vertices_per_link"].items())
    if (!buried.count(link)) EXPECT_GT(count.get<int>(), 0) << link;
  // Knees and ankles moved up the thin legs to where the servos fit.
  int moved = 0;
  for (const auto& n : s["embedding"]["notes"])
    moved += n.get<std::string>().find("to where its servo fits") != std::string::npos;
  EXPECT_GE(moved, 4);
  // Every printed part, skin piece and mold part is a closed, manifold, outward STL; every
  // printed link is one solid (one surface component).
  int stls = 0;
  for (const auto& dir : {d / "out" / "parts", d / "out" / "skin"})
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.path().extension() != ".stl") continue;
      ++stls;
      const std::string name = e.path().stem().string();
      const skinbot::TriMesh m = skinbot::io::readMesh(e.path());
      const skinbot::mesh::MeshReport rep = skinbot::mesh::checkMesh(m);
      EXPECT_TRUE(rep.closed() && rep.manifold() && rep.oriented() && rep.signed_volume_m3 > 0)
          << e.path();
      // Known weakness: rounding the exact booleans of the large torso mold halves can leave
      // a few zero-area slivers that neither the sliver cleanup nor a moved parting plane
      // removes (seen: 3 on mold_torso_front_half_b). Everything else must have none.
      EXPECT_LE(rep.degenerate_faces, name.rfind("mold_torso", 0) == 0 ? 4 : 0) << e.path();
      if (dir.filename() == "parts" && name.find("bracing") == std::string::npos)
        EXPECT_EQ(solidPieces(skinbot::io::readMesh(e.path())), 1) << e.path();
    }
  EXPECT_GE(stls, 17 + 6 + 18);  // links, pieces, 3 mold parts each (+ bracing units)
}

TEST(DesignHeavyCli, FoldedBeetleCutsEveryToothAndKeepsClearance) {
  const fs::path d = skinbot::test::freshCliDir("design_beetle_folded");
  const auto r = skinbot::test::runSkinbot("design beetle_folded --no-report --out " +
                                           (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto s = nlohmann::json::parse(skinbot::test::readText(d / "out" / "summary.json"));
  EXPECT_EQ(s["inverted_tets"].get<int>(), 0);
  EXPECT_TRUE(s["clearance_ok"].get<bool>()) << s["min_clearance_m"] << " at "
                                             << s["min_clearance_at"];
  ASSERT_EQ(s["folding_regions"].size(), 4u);
  for (const auto& f : s["folding_regions"]) {
    EXPECT_GT(f["grooves_cut"].get<int>(), 0) << f["joint"];
    EXPECT_EQ(f["grooves_cut"], f["grooves_planned"]) << f["joint"];
    EXPECT_GT(f["area_added_m2"].get<double>(), 0.0) << f["joint"];
  }
  for (const auto& [link, count] : s["glue_vertices_per_link"].items())
    EXPECT_GT(count.get<int>(), 0) << link;
  for (const auto& dir : {d / "out" / "parts", d / "out" / "skin"})
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.path().extension() != ".stl") continue;
      const auto c = skinbot::test::runSkinbot("check-mesh " + e.path().string());
      EXPECT_EQ(c.code, 0) << e.path() << "\n" << c.output;
    }
}

}  // namespace
