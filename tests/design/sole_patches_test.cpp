// Foot sole patches (design/sole_patches.h): four feet of five non-empty patches, all on the
// flat sole, split around each sole's centroid.
#include <gtest/gtest.h>

#include <set>

#include "core/error.h"
#include "design/sole_patches.h"
#include "skin_fixture.h"

using namespace skinbot;

TEST(SkinSole, BeetleHasFourFeetOfFivePatchesOnTheSole) {
  const skin_test::RobotSkin b = skin_test::buildRobotSkin("beetle");
  design::SolePatchOptions opt;
  const std::vector<design::SolePatch> patches = design::findSolePatches(b.outer, b.robot, opt);
  ASSERT_EQ(patches.size(), 20u);
  std::set<int> all, feet;
  std::set<std::string> legs;
  for (size_t k = 0; k < patches.size(); ++k) {
    const design::SolePatch& p = patches[k];
    EXPECT_EQ(p.patch, static_cast<int>(k % 5));
    EXPECT_FALSE(p.vertices.empty()) << p.leg << " patch " << p.patch;
    feet.insert(p.foot_link);
    legs.insert(p.leg);
    EXPECT_EQ(b.robot.links[static_cast<size_t>(p.foot_link)].kind, "leg");
    EXPECT_EQ(b.robot.links[static_cast<size_t>(p.foot_link)].leg, p.leg);
    Vec3 c = Vec3::Zero();
    for (int v : p.vertices) {
      EXPECT_LT(b.outer.V(v, 2), opt.sole_height_m) << "vertex " << v << " is not on the sole";
      EXPECT_TRUE(all.insert(v).second) << "vertex " << v << " in two patches";
      c += b.outer.V.row(v).transpose();
    }
    c /= static_cast<double>(p.vertices.size());
    EXPECT_LT((c - p.p_WC).norm(), 1e-12);
    EXPECT_TRUE(std::is_sorted(p.vertices.begin(), p.vertices.end()));
  }
  EXPECT_EQ(feet.size(), 4u);
  EXPECT_EQ(legs.size(), 4u);
  // Geometry of the split: per foot, the quadrant patches lie on their side of the centre
  // patch, which is nearest to the sole centroid; each foot's sole is under its foot tip.
  for (size_t f = 0; f < 4; ++f) {
    const design::SolePatch* q = &patches[5 * f];
    Vec3 sole = Vec3::Zero();
    size_t n = 0;
    for (int k = 0; k < 5; ++k) {
      sole += q[k].p_WC * static_cast<double>(q[k].vertices.size());
      n += q[k].vertices.size();
    }
    sole /= static_cast<double>(n);
    EXPECT_LT((q[0].p_WC - sole).head<2>().norm(), 0.01);
    const double sx[5] = {0, 1, -1, -1, 1}, sy[5] = {0, 1, 1, -1, -1};
    for (int k = 1; k < 5; ++k) {
      EXPECT_GT(sx[k] * (q[k].p_WC.x() - sole.x()), 0) << q[0].leg << " patch " << k;
      EXPECT_GT(sy[k] * (q[k].p_WC.y() - sole.y()), 0) << q[0].leg << " patch " << k;
    }
    const Vec3 tip = b.robot.links[static_cast<size_t>(q[0].foot_link)].endW();
    EXPECT_LT((tip - sole).head<2>().norm(), 0.05) << q[0].leg;
  }
  // Every sole vertex of the body (they are all under feet) is in a patch.
  int sole_vertices = 0;
  for (int v = 0; v < b.outer.numVertices(); ++v)
    sole_vertices += b.outer.V(v, 2) < opt.sole_height_m ? 1 : 0;
  EXPECT_EQ(static_cast<int>(all.size()), sole_vertices);
  std::printf("beetle soles: %d vertices;", sole_vertices);
  for (const auto& p : patches) std::printf(" %zu", p.vertices.size());
  std::printf("\n");
  // Deterministic.
  const std::vector<design::SolePatch> again = design::findSolePatches(b.outer, b.robot, opt);
  for (size_t k = 0; k < patches.size(); ++k) EXPECT_EQ(again[k].vertices, patches[k].vertices);
}

TEST(SkinSole, AFootWithoutASoleIsNamed) {
  const skin_test::RobotSkin b = skin_test::buildRobotSkin("beetle");
  design::RobotSpec lifted = b.robot;
  const int l = lifted.linkIndex("rear_right_foot");
  ASSERT_GE(l, 0);
  // Its tip moved far away: its sole vertices now belong to no foot.
  lifted.links[static_cast<size_t>(l)].p_WJ += Vec3(0, -1.0, 0);
  try {
    design::findSolePatches(b.outer, lifted);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("rear_right_foot"), std::string::npos) << e.what();
  }
  design::SolePatchOptions bad;
  bad.sole_height_m = 0;
  EXPECT_THROW(design::findSolePatches(b.outer, b.robot, bad), Error);
}
