// Glue vertices (design/glue_vertices.h): every skinned link of the beetle is glued to the
// inner skin around the middle of its segment, with attachment points in its link frame.
#include <gtest/gtest.h>

#include <numbers>
#include <set>

#include "core/error.h"
#include "design/glue_vertices.h"
#include "skin_fixture.h"

using namespace skinbot;

namespace {

/// One shared beetle skin per test process (ctest runs each test in its own process).
const skin_test::RobotSkin& beetle() {
  static const skin_test::RobotSkin b = skin_test::buildRobotSkin("beetle");
  return b;
}

}  // namespace

TEST(SkinGlue, BeetleEveryLinkIsGluedNearTheTargetCount) {
  const skin_test::RobotSkin& b = beetle();
  design::GlueOptions opt;
  const design::GlueVertices g = design::findGlueVertices(b.shell, b.robot, opt);
  const int nl = static_cast<int>(b.robot.links.size());
  ASSERT_EQ(static_cast<int>(g.count_per_link.size()), nl);
  const int target = opt.count_per_link * nl;
  EXPECT_NEAR(static_cast<double>(g.vertices.size()) / target, 1.0, 0.2);
  EXPECT_NEAR(static_cast<double>(g.vertices.size()) / 140.0, 1.0, 0.2)
      << "seed paper: 140 for the beetle";
  int leg_links = 0;
  for (int l = 0; l < nl; ++l) {
    EXPECT_GT(g.count_per_link[static_cast<size_t>(l)], 0)
        << b.robot.links[static_cast<size_t>(l)].name;
    if (b.robot.links[static_cast<size_t>(l)].kind == "leg") ++leg_links;
  }
  EXPECT_EQ(leg_links, 12);
  std::set<int> seen;
  std::vector<int> count(static_cast<size_t>(nl), 0);
  for (const design::GlueVertex& v : g.vertices) {
    EXPECT_TRUE(b.shell.isInner(v.skin_vertex)) << v.skin_vertex;
    EXPECT_TRUE(seen.insert(v.skin_vertex).second) << "vertex glued twice: " << v.skin_vertex;
    const design::SkeletonLink& link = b.robot.links[static_cast<size_t>(v.link)];
    // r in the link frame (world axes at rest, origin at the joint) maps back to the vertex.
    const Vec3 p_W = b.shell.tets.V.row(v.skin_vertex).transpose();
    EXPECT_LT((link.p_WJ + v.p_LG - p_W).norm(), 1e-12);
    // In the middle band, touching the ring.
    double t = 0;
    const double d = design::linkSegmentDistance(link, p_W, &t);
    EXPECT_NEAR(d, v.distance_m, 1e-12);
    EXPECT_NEAR(t, v.axial_fraction, 1e-12);
    EXPECT_GE(t, opt.band_start - 1e-12);
    EXPECT_LE(t, opt.band_end + 1e-12);
    EXPECT_LE(d, g.ring_radius_m[static_cast<size_t>(v.link)] + opt.radial_tolerance_m + 1e-12);
    // The skin vertex follows this link (its nearest).
    EXPECT_EQ(design::nearestLinkPerVertex(p_W.transpose(), b.robot)[0], v.link);
    count[static_cast<size_t>(v.link)]++;
  }
  for (int l = 0; l < nl; ++l)
    EXPECT_EQ(count[static_cast<size_t>(l)], g.count_per_link[static_cast<size_t>(l)]);
  // Leg rings hug the leg: the ring radius is about the limb radius minus the skin (2-3 cm).
  for (int l = 0; l < nl; ++l)
    if (b.robot.links[static_cast<size_t>(l)].kind == "leg") {
      EXPECT_GT(g.ring_radius_m[static_cast<size_t>(l)], 0.012)
          << b.robot.links[static_cast<size_t>(l)].name;
      EXPECT_LT(g.ring_radius_m[static_cast<size_t>(l)], 0.035)
          << b.robot.links[static_cast<size_t>(l)].name;
    }
  std::printf("beetle glue: %zu vertices;", g.vertices.size());
  for (int l = 0; l < nl; ++l)
    std::printf(" %s %d", b.robot.links[static_cast<size_t>(l)].name.c_str(),
                g.count_per_link[static_cast<size_t>(l)]);
  std::printf("\n");
  // Deterministic.
  const design::GlueVertices again = design::findGlueVertices(b.shell, b.robot, opt);
  ASSERT_EQ(again.vertices.size(), g.vertices.size());
  for (size_t k = 0; k < g.vertices.size(); ++k)
    EXPECT_EQ(again.vertices[k].skin_vertex, g.vertices[k].skin_vertex);
}

TEST(SkinGlue, GlueSpreadsAroundTheLegs) {
  // With one vertex per angular sector, a free-standing leg link's glue vertices surround
  // its axis: their directions from the axis do not all lie in one half-plane. (The upper
  // legs blend into the body, where the skin is far from the ring on the inner side.)
  const skin_test::RobotSkin& b = beetle();
  const design::GlueVertices g = design::findGlueVertices(b.shell, b.robot);
  for (size_t l = 0; l < b.robot.links.size(); ++l) {
    const design::SkeletonLink& link = b.robot.links[l];
    if (link.kind != "leg" || link.leg_link_index < 1) continue;
    Vec3 mean = Vec3::Zero();
    double spread = 0;
    int k = 0;
    for (const design::GlueVertex& v : g.vertices) {
      if (v.link != static_cast<int>(l)) continue;
      Vec3 r = v.p_LG - link.start_offset_m * link.direction_W;
      r -= r.dot(link.direction_W) * link.direction_W;
      mean += r.normalized();
      spread += 1;
      ++k;
    }
    ASSERT_GT(k, 0);
    EXPECT_LT(mean.norm() / spread, 0.5) << link.name << ": glue vertices bunched on one side";
  }
}

TEST(SkinGlue, ALinkOutsideTheSkinIsNamedInTheError) {
  skin_test::RobotSkin b = beetle();
  design::RobotSpec moved = b.robot;
  const int l = moved.linkIndex("front_left_foot");
  ASSERT_GE(l, 0);
  moved.links[static_cast<size_t>(l)].p_WJ += Vec3(0, 0, 1.0);  // a metre above the body
  try {
    design::findGlueVertices(b.shell, moved);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("front_left_foot"), std::string::npos) << e.what();
  }
  // Declaring it skinless is accepted; it then gets no glue.
  design::GlueOptions opt;
  opt.links_without_skin = {"front_left_foot"};
  const design::GlueVertices g = design::findGlueVertices(b.shell, moved, opt);
  EXPECT_EQ(g.count_per_link[static_cast<size_t>(l)], 0);
  opt.links_without_skin = {"no_such_link"};
  EXPECT_THROW(design::findGlueVertices(b.shell, b.robot, opt), Error);
  design::GlueOptions bad;
  bad.band_start = 0.8;
  bad.band_end = 0.2;
  EXPECT_THROW(design::findGlueVertices(b.shell, b.robot, bad), Error);
}

TEST(SkinGlue, NearestLinkPicksTheClosestSegment) {
  design::RobotSpec r;
  design::SkeletonLink a, c;
  a.name = "a";
  a.p_WJ = Vec3::Zero();
  a.direction_W = Vec3::UnitX();
  a.length_m = 1.0;
  c.name = "c";
  c.p_WJ = Vec3(0, 1, 0);
  c.direction_W = Vec3::UnitX();
  c.length_m = 1.0;
  c.start_offset_m = 0.5;  // spans x in [0.5, 1.5]
  r.links = {a, c};
  MatX3 V(4, 3);
  V << 0.2, 0.4, 0, 0.2, 0.6, 0, 1.4, 0.9, 0, -5, 0.6, 0;
  const VecXi n = design::nearestLinkPerVertex(V, r);
  EXPECT_EQ(n[0], 0);
  EXPECT_EQ(n[1], 1);  // (0.2, 0.6) is 0.6 from a, sqrt(0.09 + 0.16) = 0.5 from c's start
  EXPECT_EQ(n[2], 1);
  EXPECT_EQ(n[3], 0);
  double t = -1;
  EXPECT_NEAR(design::linkSegmentDistance(c, Vec3(1.0, 1.2, 0), &t), 0.2, 1e-15);
  EXPECT_NEAR(t, 0.5, 1e-15);
}
