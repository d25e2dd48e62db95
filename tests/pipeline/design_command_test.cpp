// End-to-end tests of `skinbot design`: bad body meshes fail with a message naming the
// problem, exit 2 and leave nothing behind.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "pipeline/cli_short_names.h"
#include "pipeline/cli_util.h"
#include "report/format_quantity.h"
#include "support/pdf_tools.h"

namespace fs = std::filesystem;

namespace {

fs::path designDir(const std::string& name) { return skinbot::test::freshCliDir("design_" + name); }

struct Obj {
  std::vector<std::array<double, 3>> v;
  std::vector<std::array<int, 3>> f;  // 0-based
  int add(double x, double y, double z) {
    v.push_back({x, y, z});
    return static_cast<int>(v.size()) - 1;
  }
  [[nodiscard]] std::string text() const {
    std::ostringstream s;
    for (const auto& p : v) s << "v " << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
    for (const auto& t : f) s << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
    return s.str();
  }
};

/// An n x n grid of quads on each face of the box [x0, x0 + s]^3 (outward), optionally
/// leaving out one whole face (`skip_face` 0..5, -1 none).
void addGridCube(Obj& o, double x0, double s, int n, int skip_face = -1) {
  // face k: axis a = k / 2, side = k % 2 (0: min, 1: max)
  for (int k = 0; k < 6; ++k) {
    if (k == skip_face) continue;
    const int a = k / 2, b = (a + 1) % 3, c = (a + 2) % 3;
    const bool maxside = k % 2 == 1;
    std::vector<int> id((n + 1) * (n + 1));
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        std::array<double, 3> p{};
        p[a] = x0 + (maxside ? s : 0.0);
        p[b] = x0 + s * i / n;
        p[c] = x0 + s * j / n;
        id[i * (n + 1) + j] = o.add(p[0], p[1], p[2]);
      }
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const int p00 = id[i * (n + 1) + j], p10 = id[(i + 1) * (n + 1) + j],
                  p01 = id[i * (n + 1) + j + 1], p11 = id[(i + 1) * (n + 1) + j + 1];
        // (b, c, a) is right-handed: b x c = a, so (p00, p10, p11) faces +a.
        if (maxside) {
          o.f.push_back({p00, p10, p11});
          o.f.push_back({p00, p11, p01});
        } else {
          o.f.push_back({p00, p11, p10});
          o.f.push_back({p00, p01, p11});
        }
      }
  }
}

/// A robot file: the beetle's, with its body mesh replaced by `mesh` (no implicit shape).
fs::path robotWithMesh(const fs::path& dir, const std::string& mesh_text) {
  std::string robot =
      skinbot::test::readText(fs::path(SKINBOT_SOURCE_DIR) / "robots/beetle/robot.toml");
  robot.replace(robot.find("shape = \"shape.toml\"\n"), 21, "");
  std::ofstream(dir / "robot.toml") << robot;
  std::ofstream(dir / "body.obj") << mesh_text;
  return dir / "robot.toml";
}

void expectDesignFails(const std::string& name, const std::string& mesh_text,
                       const std::vector<std::string>& words) {
  const fs::path d = designDir(name);
  const fs::path robot = robotWithMesh(d, mesh_text);
  const Result r = run("design " + robot.string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  for (const auto& w : words)
    EXPECT_NE(r.output.find(w), std::string::npos) << w << "\n" << r.output;
  EXPECT_NE(r.output.find("body.obj"), std::string::npos) << "names the file\n" << r.output;
  EXPECT_FALSE(fs::exists(d / "out")) << "nothing written for " << name;
}

}  // namespace

TEST(DesignCli, FlatMeshFailsNamingTheFlatAxis) {
  // A closed, manifold, zero-volume "pillow": both sides of a square in the plane z = 0.
  Obj o;
  const int n = 6;
  std::vector<int> id;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) id.push_back(o.add(0.4 * i / n, 0.3 * j / n, 0.0));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int a = id[i * (n + 1) + j], b = id[(i + 1) * (n + 1) + j],
                c = id[(i + 1) * (n + 1) + j + 1], e = id[i * (n + 1) + j + 1];
      o.f.push_back({a, b, c});
      o.f.push_back({a, c, e});
      o.f.push_back({a, c, b});
      o.f.push_back({a, e, c});
    }
  expectDesignFails("flat", o.text(), {"thickness", "z"});
}

TEST(DesignCli, OpenMeshWithALargeHoleFailsNamingTheBoundary) {
  Obj o;
  addGridCube(o, 0.0, 0.3, 6, /*skip_face=*/5);  // the top face is missing
  expectDesignFails("open", o.text(), {"open boundary", "24"});
}

TEST(DesignCli, NonManifoldMeshFailsNamingTheEdge) {
  // Two cubes sharing one edge (x = y = 0.2, 0 <= z <= 0.2): once coincident vertices
  // are merged, that edge has four faces.
  Obj o;
  addGridCube(o, 0.0, 0.2, 2);
  Obj c;
  addGridCube(c, 0.0, 0.2, 2);
  const int off = static_cast<int>(o.v.size());
  for (const auto& p : c.v) o.add(p[0] + 0.2, p[1] + 0.2, p[2]);
  for (const auto& t : c.f) o.f.push_back({t[0] + off, t[1] + off, t[2] + off});
  expectDesignFails("nonmanifold", o.text(), {"non-manifold"});
}

TEST(DesignCli, BeetleDesignKeepsClearanceGluesEveryLinkAndWritesClosedParts) {
  const fs::path d = designDir("beetle");
  const Result r = run("design beetle --skin-vertices 3000 --out " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto s = nlohmann::json::parse(skinbot::test::readText(d / "out" / "summary.json"));
  // The figures the issue names, plainly.
  for (const char* k : {"joints", "skin_vertices", "glue_vertices", "weight_kg", "skin_mass_kg",
                        "min_clearance_m", "min_dihedral_deg", "inverted_tets"})
    EXPECT_TRUE(s.contains(k)) << k;
  EXPECT_EQ(s["joints"].get<int>(), 12);
  EXPECT_GT(s["skin_vertices"].get<int>(), 2500);
  EXPECT_EQ(s["inverted_tets"].get<int>(), 0);
  EXPECT_GT(s["min_dihedral_deg"].get<double>(), 0.0);
  EXPECT_TRUE(s["clearance_ok"].get<bool>()) << s["min_clearance_m"];
  EXPECT_GE(s["min_clearance_m"].get<double>(), s["required_clearance_m"].get<double>());
  EXPECT_NEAR(s["weight_kg"].get<double>(), 3.9, 1e-3);
  EXPECT_GT(s["skin_mass_kg"].get<double>(), 0.5);
  // Every link carries skin on the beetle, so every link has glue vertices.
  for (const auto& [link, count] : s["glue_vertices_per_link"].items())
    EXPECT_GT(count.get<int>(), 0) << link;
  EXPECT_EQ(s["skin_pieces"].get<int>(), 6);
  // Every printed part, skin piece and mold part is a closed, manifold, outward STL.
  int stls = 0;
  for (const auto& dir : {d / "out" / "parts", d / "out" / "skin"})
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.path().extension() != ".stl") continue;
      ++stls;
      const Result c = run("check-mesh " + e.path().string());
      EXPECT_EQ(c.code, 0) << e.path() << "\n" << c.output;
    }
  EXPECT_GE(stls, 13 + 12 + 6 + 18);  // links, bracing units, pieces, 3 mold parts each
  for (const char* f : {"report.pdf", "robot/skin.vtk", "robot/skin.msh", "robot/beetle.urdf",
                        "parts/bom.csv", "renders/skeletal_line.png", "renders/glue_vertices.png"})
    EXPECT_TRUE(fs::exists(d / "out" / f)) << f;
  // The report opens without warnings in poppler and passes qpdf --check; its numbers are
  // rounded (no 0.0014240974939359224 m³) and one quantity reads the same everywhere.
  skinbot::test::expectCleanPdf(d / "out" / "report.pdf");
  const std::string text = skinbot::test::pdfText(d / "out" / "report.pdf");
  std::smatch long_number;
  EXPECT_FALSE(std::regex_search(text, long_number, std::regex(R"([0-9]\.[0-9]{7,})")))
      << long_number.str();
  const std::string volume = skinbot::report::formatQuantity(s["skin_volume_m3"].get<double>(), "m³");
  size_t volumes = 0;
  for (size_t at = 0; (at = text.find(volume, at)) != std::string::npos; ++at) ++volumes;
  EXPECT_EQ(volumes, 2u) << volume << ": the skin volume in Body and mass and in Skin";
}
