// Issue 14, default suite: the cow designed from its own file and from one copy that changes
// everything the design must not depend on at once (millimetres with length_m still 1.0, every
// face flipped, vertices and faces shuffled, exact duplicate vertices, the axes turned with
// up_axis / forward_axis restated) at 3,000 skin vertices without fabrication: the same design
// within the tolerances. Each transform alone, the holes, STL / PLY and the built-in
// bodies are in design_invariance_heavy_test.cpp.
#include "design/design_invariance.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "io/mesh_io.h"

namespace design_invariance_test {

using namespace skinbot;
using namespace invariance;

const fs::path kCow = fs::path(SKINBOT_SOURCE_DIR) / "robots/cow/robot.toml";

struct CowPair {
  design::DesignedRobot ref, copy;
  double seconds = 0;
};

/// Both designs, computed once for the tests below.
const CowPair& cowPair() {
  static const std::unique_ptr<CowPair> pair = [] {
    const auto t0 = std::chrono::steady_clock::now();
    auto p = std::make_unique<CowPair>();
    design::DesignOptions o = testOptions(3000);
    o.skeletal_line = false;  // embedding computes its own; the report's copy is not compared
    p->ref = design::designRobot(design::loadRobot(kCow), o);
    const TriMesh cow = io::readMesh(kCow.parent_path() / "cow.obj");
    const TriMesh all = rotated(withDuplicateVertices(shuffled(flipped(scaled(cow, 1000.0)))));
    const fs::path dir = fs::temp_directory_path() / "skinbot_invariance_cow_all";
    fs::create_directories(dir);
    writeText(dir / "cow_mm.obj", exactObj(all));
    BodyKeys keys;
    keys.length_m = 1.0;
    keys.up_axis = rotatedAxis("+y");
    keys.forward_axis = rotatedAxis("+x");
    p->copy =
        design::designRobot(design::loadRobot(writeRobotCopy(kCow, dir, "cow_mm.obj", keys)), o);
    fs::remove_all(dir);
    p->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("cow and its transformed copy designed in %.1f s\n", p->seconds);
    return p;
  }();
  return *pair;
}

TEST(DesignInvariance, CowCopyInMillimetresFlippedShuffledRotatedIsTheSameDesign) {
  const CowPair& p = cowPair();
  expectSameDesign(p.ref, p.copy, "mm + flipped + shuffled + duplicates + rotated");
  // The cow's hooves are small for a 3,000-vertex skin: their soles are refined (and cut
  // where needed) so that every foot has its 5 patches, in both designs.
  EXPECT_EQ(p.ref.soles.size(), 20u);
  EXPECT_EQ(p.ref.flat_soles.feet.size(), 4u);
  // What the intake did to the copy is reported: the flips and the merged duplicates.
  ASSERT_TRUE(p.copy.robot.body.intake.has_value());
  EXPECT_GT(p.copy.robot.body.intake->count(mesh::repair_names::kFlippedFaces), 0);
  EXPECT_GT(p.copy.robot.body.intake->count(mesh::repair_names::kMergedVertices), 0);
}

TEST(DesignInvariance, CowCopyHasTheSameBodyAndSkeleton) {
  const CowPair& p = cowPair();
  // The intake sees the same numbers in any unit, order and axes, and the placed body is
  // rounded to the nanometre: the body in the world frame is the same, bit for bit, and so
  // is the skeleton embedded in it (its skeletal line is not stable under rounding: a
  // 1e-16 m difference moved the torso centre by 2.6 mm).
  EXPECT_EQ(p.copy.robot.body_mesh.F, p.ref.robot.body_mesh.F);
  EXPECT_EQ(p.copy.robot.body_mesh.V, p.ref.robot.body_mesh.V);
  for (size_t i = 0; i < p.ref.robot.links.size(); ++i)
    EXPECT_EQ(p.copy.robot.links[i].p_WJ, p.ref.robot.links[i].p_WJ) << p.ref.robot.links[i].name;
}

}  // namespace design_invariance_test
