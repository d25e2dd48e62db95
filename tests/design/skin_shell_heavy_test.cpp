// The skin pipeline on all three built-in robots: remesh -> shell -> glue -> sole patches,
// with the figures printed (counts, quality, timings) and the beetle's skin written as VTK
// to $SKINBOT_SKIN_VTK (default /tmp/beetle_skin.vtk) for ParaView.
#include <gtest/gtest.h>

#include <cstdlib>

#include "core/timer.h"
#include "design/glue_vertices.h"
#include "design/sole_patches.h"
#include "io/atomic_file.h"
#include "io/vtk_writer.h"
#include "skin_fixture.h"

using namespace skinbot;

class SkinDemo : public ::testing::TestWithParam<const char*> {};

TEST_P(SkinDemo, BuildsTheSkinAndReportsIt) {
  const std::string name = GetParam();
  StageTimes times;
  skin_test::RobotSkin s;
  {
    ScopedStage st(times, "load");
    s.robot = design::loadRobot(std::filesystem::path(SKINBOT_SOURCE_DIR) / "robots" / name /
                                "robot.toml");
    s.shape = design::loadBodyShape(*s.robot.body.shape, s.robot);
  }
  {
    ScopedStage st(times, "remesh");
    mesh::RemeshOptions ro;
    ro.target_vertices = skin_test::paperSkinVertices(name) / 2;
    ro.target_edge_length_m =
        mesh::edgeLengthForVertexCount(s.robot.skin_area_m2, ro.target_vertices);
    s.outer = mesh::remeshImplicit(s.shape.shape, ro, &s.remesh);
  }
  {
    ScopedStage st(times, "shell");
    s.shell =
        design::buildSkinShell(s.outer, s.shape.shape, s.robot.skin, s.robot.foot_zone_height_m);
  }
  design::GlueVertices glue;
  {
    ScopedStage st(times, "glue");
    glue = design::findGlueVertices(s.shell, s.robot);
  }
  std::vector<design::SolePatch> soles;
  {
    ScopedStage st(times, "soles");
    soles = design::findSolePatches(s.outer, s.robot);
  }
  const design::SkinShellQuality& q = s.shell.quality;
  EXPECT_EQ(q.inverted_final, 0);
  EXPECT_EQ(soles.size(), 20u);
  EXPECT_NEAR(s.shell.tets.numVertices() / static_cast<double>(skin_test::paperSkinVertices(name)),
              1.0, 0.05);
  std::printf(
      "%s: %d skin vertices (paper %d), %d tets, outer %d vertices (L = %.2f mm, min angle %.1f "
      "deg), "
      "min dihedral %.1f deg, max %.1f, clamped %d, inverted %d -> %d, volume %.0f cm^3, skin mass "
      "%.2f kg\n",
      name.c_str(), s.shell.tets.numVertices(), skin_test::paperSkinVertices(name),
      s.shell.tets.numTets(), s.outer.numVertices(), s.remesh.edge_length_m * 1e3,
      s.remesh.quality.min_angle_deg, q.min_dihedral_deg, q.max_dihedral_deg, q.clamped_vertices,
      q.inverted_initial, q.inverted_final, q.volume_m3 * 1e6,
      q.volume_m3 * s.robot.skin.density_kg_m3);
  std::printf("  dihedral histogram (10 deg bins):");
  for (int h : q.dihedral_histogram) std::printf(" %d", h);
  std::printf("\n  glue: %zu vertices (paper: beetle 140, monster 301, lizard 176):",
              glue.vertices.size());
  for (size_t l = 0; l < s.robot.links.size(); ++l)
    std::printf(" %s=%d", s.robot.links[l].name.c_str(), glue.count_per_link[l]);
  std::printf("\n  sole patch sizes:");
  for (const auto& p : soles) std::printf(" %zu", p.vertices.size());
  std::printf("\n  times (s):");
  for (const auto& [stage, sec] : times.all()) std::printf(" %s %.2f", stage.c_str(), sec);
  std::printf("\n");

  if (name == "beetle") {
    VecXi glue_link = VecXi::Constant(s.shell.tets.numVertices(), -1);
    for (const auto& g : glue.vertices) glue_link[g.skin_vertex] = g.link;
    VecX glue_d = glue_link.cast<double>();
    const char* env = std::getenv("SKINBOT_SKIN_VTK");
    const std::string path = env ? env : "/tmp/beetle_skin.vtk";
    io::writeFileAtomic(path, io::tetMeshToVtk(s.shell.tets, {{"region", s.shell.tet_region}},
                                               {{"thickness_m", s.shell.thickness_m},
                                                {"glue_link", glue_d},
                                                {"layer", s.shell.vertex_layer.cast<double>()}},
                                               "skinbot beetle skin"));
    std::printf("  wrote %s\n", path.c_str());
  }
}

INSTANTIATE_TEST_SUITE_P(BuiltinRobots, SkinDemo, ::testing::Values("beetle", "monster", "lizard"),
                         [](const auto& info) { return std::string(info.param); });
