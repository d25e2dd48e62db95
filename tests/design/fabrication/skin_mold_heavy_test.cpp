// Skin pieces and molds of the beetle at the test size (3000 skin vertices) or, with
// SKINBOT_FULL=1, at the seed paper's 14,152: every part closed, with the time per stage.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>

#include "design/fabrication/skin_fabrication_writer.h"
#include "design/fabrication/skin_mold.h"
#include "design/fabrication/skin_pieces.h"
#include "design/robot_spec.h"
#include "mesh/mesh_check.h"
#include "pipeline/skinned_robot.h"

using namespace skinbot;
namespace fab = skinbot::design::fabrication;

namespace {
double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

TEST(FabricationMoldsHeavy, BeetlePiecesAndMoldsAreClosed) {
  const char* full = std::getenv("SKINBOT_FULL");
  const bool big = full && std::string(full) == "1";
  const design::RobotSpec robot = design::loadRobot(std::filesystem::path(SKINBOT_SOURCE_DIR) /
                                                    "robots" / "beetle" / "robot.toml");
  pipeline::SkinnedRobotOptions o;
  o.skin_vertices = big ? robot.skin.tet_mesh_vertices : 3000;
  auto t0 = std::chrono::steady_clock::now();
  const design::SkinShell shell = pipeline::buildSkinnedRobot(robot, o).design.shell;
  const double t_skin = secondsSince(t0);
  t0 = std::chrono::steady_clock::now();
  const std::vector<fab::SkinPiece> pieces = fab::splitSkinPieces(shell, robot);
  const double t_pieces = secondsSince(t0);
  t0 = std::chrono::steady_clock::now();
  std::vector<fab::SkinMold> molds;
  for (const auto& p : pieces) molds.push_back(fab::buildSkinMold(p));
  const double t_molds = secondsSince(t0);
  t0 = std::chrono::steady_clock::now();
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "skinbot_fab_heavy_test";
  fab::writeSkinFabrication(dir, pieces, molds);
  const double t_write = secondsSince(t0);
  std::filesystem::remove_all(dir);
  std::printf(
      "beetle %d skin vertices, %d tets: skin %.2f s, pieces %.3f s, molds %.2f s, "
      "write %.2f s\n",
      shell.tets.numVertices(), shell.tets.numTets(), t_skin, t_pieces, t_molds, t_write);
  ASSERT_EQ(pieces.size(), 6u);
  for (size_t i = 0; i < pieces.size(); ++i) {
    const fab::SkinMold& m = molds[i];
    std::printf("  %-12s %5zu tets, %4d+%4d+%4d mold faces, %.2f s\n", pieces[i].name.c_str(),
                pieces[i].tets.size(), m.half_a.numFaces(), m.half_b.numFaces(), m.core.numFaces(),
                m.build_s);
    for (const TriMesh* part : {&pieces[i].surface, &m.half_a, &m.half_b, &m.core})
      EXPECT_TRUE(mesh::checkMesh(*part).watertight()) << pieces[i].name;
  }
}

// The other built-in robots (tail, head): four legs + two torso halves, all parts closed.
TEST(FabricationMoldsHeavy, MonsterAndLizardPiecesAndMoldsAreClosed) {
  for (const char* name : {"monster", "lizard"}) {
    SCOPED_TRACE(name);
    const design::RobotSpec robot = design::loadRobot(std::filesystem::path(SKINBOT_SOURCE_DIR) /
                                                      "robots" / name / "robot.toml");
    pipeline::SkinnedRobotOptions o;
    o.skin_vertices = 3000;
    const design::SkinShell shell = pipeline::buildSkinnedRobot(robot, o).design.shell;
    const std::vector<fab::SkinPiece> pieces = fab::splitSkinPieces(shell, robot);
    ASSERT_EQ(pieces.size(), 6u);
    size_t tets = 0;
    for (const auto& p : pieces) {
      tets += p.tets.size();
      EXPECT_TRUE(mesh::checkMesh(p.surface).watertight()) << p.name;
      std::printf("%s %-12s %5zu tets, %zu seams\n", name, p.name.c_str(), p.tets.size(),
                  p.seam_loops.size());
      const fab::SkinMold m = fab::buildSkinMold(p);
      // The mold parts are cleaned at STL (float) precision, with a parting-plane retry:
      // closed, manifold, outward and without zero-area slivers.
      for (const TriMesh* part : {&m.half_a, &m.half_b, &m.core}) {
        const mesh::MeshReport r = mesh::checkMesh(*part);
        EXPECT_TRUE(r.watertight()) << p.name << ": "
                                    << (r.problems().empty() ? "" : r.problems()[0]);
      }
    }
    EXPECT_EQ(tets, static_cast<size_t>(shell.tets.numTets()));
  }
}
