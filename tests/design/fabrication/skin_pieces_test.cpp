// Skin pieces (design/fabrication/skin_pieces.h): the beetle's skin cut into one piece per
// leg and two torso halves, each a closed solid made of whole prism columns.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <set>

#include "core/error.h"
#include "design/fabrication/skin_pieces.h"
#include "fabrication_fixture.h"
#include "mesh/mesh_check.h"

using namespace skinbot;
namespace fab = skinbot::design::fabrication;

TEST(FabricationPieces, BeetlePiecesPartitionTheSkinIntoClosedSolids) {
  const fabrication_test::BeetleSkin& b = fabrication_test::beetleSkin();
  const design::SkinShell& shell = b.shell;
  const std::vector<fab::SkinPiece> pieces = fab::splitSkinPieces(shell, b.robot);

  // 4 legs + 2 torso halves.
  ASSERT_EQ(pieces.size(), 6u);
  std::set<std::string> names;
  int legs = 0;
  for (const auto& p : pieces) {
    names.insert(p.name);
    legs += p.kind == "leg";
  }
  EXPECT_EQ(legs, 4);
  EXPECT_TRUE(names.count("front_left") && names.count("rear_right") &&
              names.count("torso_front") && names.count("torso_rear"));

  // Tets partition the shell, in whole prism columns.
  std::vector<int> owner(static_cast<size_t>(shell.tets.numTets()), -1);
  std::vector<int> face_owner(static_cast<size_t>(shell.outer_faces.rows()), -1);
  for (size_t p = 0; p < pieces.size(); ++p) {
    for (const int f : pieces[p].outer_faces) {
      EXPECT_EQ(face_owner[static_cast<size_t>(f)], -1) << "outer face " << f << " in two pieces";
      face_owner[static_cast<size_t>(f)] = static_cast<int>(p);
    }
    for (const int t : pieces[p].tets) {
      EXPECT_EQ(owner[static_cast<size_t>(t)], -1) << "tet " << t << " in two pieces";
      owner[static_cast<size_t>(t)] = static_cast<int>(p);
    }
  }
  for (int t = 0; t < shell.tets.numTets(); ++t) {
    ASSERT_GE(owner[static_cast<size_t>(t)], 0) << "tet " << t << " in no piece";
    EXPECT_EQ(owner[static_cast<size_t>(t)],
              face_owner[static_cast<size_t>(shell.tet_outer_face[t])])
        << "tet " << t << " is not with its prism column";
  }

  // Closed, manifold, outward surfaces whose volume is the tets' volume; volumes add up.
  double total = 0, shell_volume = 0;
  for (int t = 0; t < shell.tets.numTets(); ++t) {
    const Vec3 a = shell.tets.V.row(shell.tets.T(t, 0)), c1 = shell.tets.V.row(shell.tets.T(t, 1)),
               c2 = shell.tets.V.row(shell.tets.T(t, 2)), c3 = shell.tets.V.row(shell.tets.T(t, 3));
    shell_volume += (c1 - a).cross(c2 - a).dot(c3 - a) / 6.0;
  }
  for (const auto& p : pieces) {
    const mesh::MeshReport r = mesh::checkMesh(p.surface);
    EXPECT_TRUE(r.watertight()) << p.name << ": " << (r.problems().empty() ? "" : r.problems()[0]);
    EXPECT_EQ(r.components, 1) << p.name;
    EXPECT_NEAR(r.signed_volume_m3, p.volume_m3, 1e-9 * p.volume_m3) << p.name;
    EXPECT_NEAR(p.mass_kg, p.volume_m3 * b.robot.skin.density_kg_m3, 1e-12) << p.name;
    // A thickened patch with k boundary loops: chi(surface) = 2 chi(patch) = 2 (2 - k).
    EXPECT_EQ(r.euler_characteristic, 2 * (2 - static_cast<int>(p.seam_loops.size()))) << p.name;
    total += p.volume_m3;
    std::printf("piece %-12s %5zu tets %4zu outer faces, %.1f cm3, %.0f g, %zu seams, moved %d\n",
                p.name.c_str(), p.tets.size(), p.outer_faces.size(), p.volume_m3 * 1e6,
                p.mass_kg * 1e3, p.seam_loops.size(), p.moved_columns);
  }
  EXPECT_NEAR(total, shell_volume, 1e-9 * shell_volume);

  // Longest outer edge: the seam follows mesh edges, so it strays about one edge from a plane.
  double h = 0;
  for (int f = 0; f < shell.outer_faces.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      h = std::max(h, (shell.tets.V.row(shell.outer_faces(f, k)) -
                       shell.tets.V.row(shell.outer_faces(f, (k + 1) % 3)))
                          .norm());
  for (const auto& p : pieces) {
    if (p.kind != "leg") continue;
    // One seam, to a torso half, a near-planar section perpendicular to the first link.
    ASSERT_EQ(p.seam_loops.size(), 1u) << p.name;
    EXPECT_EQ(p.seam_neighbours[0].rfind("torso", 0), 0u)
        << p.name << " meets " << p.seam_neighbours[0];
    const auto hip_it =
        std::find_if(b.robot.links.begin(), b.robot.links.end(),
                     [&](const auto& l) { return l.leg == p.name && l.leg_link_index == 0; });
    ASSERT_NE(hip_it, b.robot.links.end()) << p.name;
    const design::SkeletonLink& hip = *hip_it;
    double lo = 1e9, hi = -1e9;
    for (const int v : p.seam_loops[0]) {
      const double s = (p.surface.V.row(v).transpose() - hip.p_WJ).dot(hip.direction_W);
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
    EXPECT_LT(hi - lo, 2 * h) << p.name << ": seam spread along the hip link";
    // The inner seam is the inner copy of the outer seam.
    ASSERT_EQ(p.inner_seam_loops[0].size(), p.seam_loops[0].size());
    for (size_t k = 0; k < p.seam_loops[0].size(); ++k)
      EXPECT_EQ(p.surface_vertex[p.inner_seam_loops[0][k]],
                shell.innerVertex(p.surface_vertex[p.seam_loops[0][k]]));
  }
  // Torso halves: front in front (their outer skin centroids).
  auto centroidX = [&](const fab::SkinPiece& p) {
    double x = 0;
    for (const int f : p.outer_faces)
      for (int k = 0; k < 3; ++k) x += shell.tets.V(shell.outer_faces(f, k), 0);
    return x / (3.0 * static_cast<double>(p.outer_faces.size()));
  };
  const auto find = [&](const std::string& n) {
    return *std::find_if(pieces.begin(), pieces.end(), [&](const auto& p) { return p.name == n; });
  };
  EXPECT_GT(centroidX(find("torso_front")), centroidX(find("torso_rear")));
  EXPECT_EQ(find("torso_front").seam_loops.size(), 3u) << "mid cut and two leg seams";

  // Deterministic.
  const std::vector<fab::SkinPiece> again = fab::splitSkinPieces(shell, b.robot);
  ASSERT_EQ(again.size(), pieces.size());
  for (size_t p = 0; p < pieces.size(); ++p) EXPECT_EQ(again[p].tets, pieces[p].tets);
}

TEST(FabricationPieces, LeftRightSplitAlsoPartitions) {
  const fabrication_test::BeetleSkin& b = fabrication_test::beetleSkin();
  fab::SkinPieceOptions o;
  o.torso_split = fab::TorsoSplit::kLeftRight;
  const std::vector<fab::SkinPiece> pieces = fab::splitSkinPieces(b.shell, b.robot, o);
  ASSERT_EQ(pieces.size(), 6u);
  size_t tets = 0;
  for (const auto& p : pieces) {
    tets += p.tets.size();
    EXPECT_TRUE(mesh::checkMesh(p.surface).watertight()) << p.name;
  }
  EXPECT_EQ(tets, static_cast<size_t>(b.shell.tets.numTets()));
  EXPECT_EQ(pieces[4].name, "torso_left");
  EXPECT_THROW(
      fab::splitSkinPieces(b.shell, b.robot, {fab::TorsoSplit::kFrontRear, 2.0, 0.8, 1.5, -1.0}),
      Error);
}
