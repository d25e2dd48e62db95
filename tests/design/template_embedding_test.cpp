#include "design/template_embedding.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "design/robot_spec.h"
#include "io/mesh_io.h"
#include "mesh/mesh_repair.h"
#include "skeleton_test_util.h"

using namespace skinbot;
namespace fs = std::filesystem;

namespace {

const fs::path kRobots = fs::path(SKINBOT_SOURCE_DIR) / "robots";

struct Beetle {
  TriMesh body;
  design::SkeletalLine line;
  design::SkeletonTemplate tpl;
  design::RobotSpec committed;
  design::EmbeddingOptions options;
  design::EmbeddedSkeleton emb;
};

const Beetle& beetle() {
  static const Beetle b = [] {
    Beetle b;
    // As loadRobot reads it: through the intake (which numbers the vertices canonically).
    b.body = io::readMesh(kRobots / "beetle" / "body.obj");
    mesh::intakeMesh(b.body, mesh::IntakeOptions{}, "beetle body.obj");
    b.line = design::extractSkeletalLine(b.body);
    b.tpl = design::loadSkeletonTemplate(kRobots / "templates" / "template1.toml");
    b.committed = design::loadRobot(kRobots / "beetle" / "robot.toml", false);
    b.options.skin_thickness_m = b.committed.skin.thickness_m;
    b.options.foot_thickness_m = b.committed.skin.foot_thickness_m;
    for (const auto& l : b.committed.links)
      if (l.leg == "front_left") b.options.max_leg_link_widths_m.push_back(l.width_m);
    b.emb = design::embedTemplate(b.tpl, b.body, b.line, b.options);
    std::printf(
        "[ timing   ] beetle: remesh %.2f s, contraction %.2f s, labelling %.2f s, "
        "embedding %.2f s\n",
        b.line.timings.remesh_s, b.line.timings.contraction_s, b.line.timings.labelling_s,
        b.emb.embedding_s);
    return b;
  }();
  return b;
}

/// Joint points of one leg in the world frame: hip, then each link's end.
std::vector<Vec3> legPoints(const design::EmbeddedSkeleton& e, bool front, bool right) {
  const design::EmbeddedLeg& leg = front ? e.front : e.rear;
  auto m = [&](Vec3 v) { return right ? Vec3(v.x(), -v.y(), v.z()) : v; };
  std::vector<Vec3> p{e.p_WTorso + m(leg.hip_m)};
  for (size_t k = 0; k < leg.lengths_m.size(); ++k)
    p.push_back(p.back() + leg.lengths_m[k] * m(leg.directions[k]));
  return p;
}

/// Smallest depth (m, negative outside; brute force) of points sampled along a segment.
double minDepth(const TriMesh& body, const Vec3& a, const Vec3& b, int samples = 11) {
  double d = std::numeric_limits<double>::max();
  for (int i = 0; i < samples; ++i) {
    const Vec3 p = a + (b - a) * (i / double(samples - 1));
    const double s = test::distanceToMesh(body, p);
    d = std::min(d, test::insideByParity(body, p) ? s : -s);
  }
  return d;
}

}  // namespace

TEST(TemplateEmbedding, BeetleLegsLieInsideTheBodyAndReachTheGround) {
  const Beetle& b = beetle();
  for (int q = 0; q < 4; ++q) {
    const std::vector<Vec3> p = legPoints(b.emb, q < 2, q % 2 == 1);
    for (size_t k = 0; k + 1 < p.size(); ++k)
      EXPECT_GT(minDepth(b.body, p[k], p[k + 1]), b.options.clearance_m)
          << design::kLegNames[q] << " link " << k;
    // The foot tip stands foot_thickness above the ground, under the limb's tip.
    EXPECT_NEAR(p.back().z(), b.options.foot_thickness_m, 1e-9) << design::kLegNames[q];
    const auto& limb = b.line.limbs[static_cast<size_t>(q)];
    const Vec3 tip = limb.points.row(limb.size() - 1).transpose();
    // Left and mirrored right legs are averaged: the tip moves by the body's asymmetry only.
    EXPECT_LT((p.back() - tip).head<2>().norm(), 0.01) << design::kLegNames[q];
  }
  for (const auto* leg : {&b.emb.front, &b.emb.rear})
    for (size_t k = 0; k < leg->widths_m.size(); ++k) {
      EXPECT_LE(leg->widths_m[k], b.options.max_leg_link_widths_m[k] + 1e-12);
      EXPECT_GE(leg->widths_m[k], b.options.min_width_m);
    }
}

TEST(TemplateEmbedding, BeetleHipsNearTheHandWrittenOnes) {
  // The committed beetle's hips (torso frame) were placed by hand where its legs leave the
  // shell. The embedding finds them where the limb line leaves the torso box; they can
  // differ by about a limb radius (the beetle's legs are 0.03 m thick: where a leg "starts"
  // inside the blended shell is defined only that well).
  const Beetle& b = beetle();
  const double tol = 0.03;
  const design::RobotSpec& r = b.committed;
  const Vec3 committed_centre = r.links[0].p_WJ;
  EXPECT_LT((b.emb.p_WTorso - committed_centre).norm(), tol)
      << "torso centre " << b.emb.p_WTorso.transpose() << " vs " << committed_centre.transpose();
  for (const char* leg : {"front_left", "rear_left"}) {
    const auto& hip =
        r.links[static_cast<size_t>(r.linkIndex(std::string(leg) + "_upper_leg"))].p_WJ;
    const Vec3 committed = hip - committed_centre;
    const Vec3 got = std::string(leg) == "front_left" ? b.emb.front.hip_m : b.emb.rear.hip_m;
    EXPECT_LT((got - committed).norm(), tol)
        << leg << " hip " << got.transpose() << " vs committed " << committed.transpose();
  }
}

TEST(TemplateEmbedding, BeetleTorsoBoxInsideTheBody) {
  const Beetle& b = beetle();
  const Vec3 h = 0.5 * b.emb.torso_size_m;
  const double margin = b.options.skin_thickness_m + b.options.clearance_m;
  for (int i = 0; i < 8; ++i) {
    const Vec3 corner = b.emb.p_WTorso + Vec3((i & 1 ? 1 : -1) * h.x(), (i & 2 ? 1 : -1) * h.y(),
                                              (i & 4 ? 1 : -1) * h.z());
    EXPECT_TRUE(test::insideByParity(b.body, corner)) << "corner " << i;
    EXPECT_GT(test::distanceToMesh(b.body, corner), margin) << "corner " << i;
  }
  // The hips sit within the torso's length.
  EXPECT_LE(std::abs(b.emb.front.hip_m.x()), h.x());
  EXPECT_LE(std::abs(b.emb.rear.hip_m.x()), h.x());
}

TEST(TemplateEmbedding, HipOverrideIsUsed) {
  const Beetle& b = beetle();
  design::EmbeddingOptions o = b.options;
  o.front_left_hip_W = b.emb.p_WTorso + Vec3(0.06, 0.05, 0.0);
  const design::EmbeddedSkeleton e = design::embedTemplate(b.tpl, b.body, b.line, o);
  EXPECT_LT((e.front.hip_m - Vec3(0.06, 0.05, 0.0)).norm(), 1e-9);
  EXPECT_NEAR(legPoints(e, true, false).back().z(), o.foot_thickness_m, 1e-9);
}

TEST(TemplateEmbedding, TemplateTailNeedsATailBranch) {
  const Beetle& b = beetle();
  ASSERT_FALSE(b.line.tail.has_value());
  const auto t2 = design::loadSkeletonTemplate(kRobots / "templates" / "template2.toml");
  try {
    design::embedTemplate(t2, b.body, b.line, b.options);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("tail"), std::string::npos) << e.what();
  }
}

TEST(TemplateEmbedding, BeetleRobotFileWithEmbedAuto) {
  // The committed beetle's robot file with its skeleton section replaced by embed = "auto".
  const fs::path dir = fs::path(testing::TempDir()) / "skinbot_embed_beetle";
  fs::create_directories(dir);
  std::ifstream in(kRobots / "beetle" / "robot.toml");
  std::ofstream out(dir / "robot.toml");
  std::string line;
  bool skip = false;
  while (std::getline(in, line)) {
    if (line.rfind("mesh = ", 0) == 0)
      line = "mesh = \"" + (kRobots / "beetle" / "body.obj").string() + "\"";
    if (line.rfind("shape = ", 0) == 0) continue;
    if (line == "[skeleton]") {
      out << "[skeleton]\ntemplate = \"template1\"\nembed = \"auto\"\n";
      skip = true;
      continue;
    }
    if (line.rfind("[skeleton.joint_limits_deg]", 0) == 0) skip = false;
    if (!skip) out << line << "\n";
  }
  out.close();
  const design::RobotSpec r = design::loadRobot(dir / "robot.toml");
  ASSERT_TRUE(r.embedding.has_value());
  EXPECT_EQ(r.links.size(), beetle().committed.links.size());
  EXPECT_EQ(r.numMotorJoints(), 12);
  EXPECT_NEAR(r.root_height_m, beetle().emb.p_WTorso.z(), 1e-9);
  for (const auto& l : r.links)
    if (l.kind == "leg" && l.leg_link_index == 2)
      EXPECT_NEAR(l.endW().z(), r.skin.foot_thickness_m, 1e-9) << l.name;
}

TEST(TemplateEmbedding, CowRobotLoadsWithEveryLinkInsideItsBody) {
  const design::RobotSpec r = design::loadRobot(kRobots / "cow" / "robot.toml");
  ASSERT_TRUE(r.embedding.has_value());
  std::printf(
      "[ timing   ] cow: remesh %.2f s (%d faces), contraction %.2f s, labelling %.2f s, "
      "embedding %.2f s\n",
      r.embedding->line_timings.remesh_s, r.embedding->remeshed_faces,
      r.embedding->line_timings.contraction_s, r.embedding->line_timings.labelling_s,
      r.embedding->embedding_s);
  for (const auto& n : r.embedding->notes) std::printf("[ note     ] cow: %s\n", n.c_str());
  EXPECT_EQ(r.numMotorJoints(), 16);
  const TriMesh& body = r.body_mesh;
  ASSERT_TRUE(r.body.length_m.has_value());
  EXPECT_NEAR(body.V.col(0).maxCoeff() - body.V.col(0).minCoeff(), *r.body.length_m, 1e-9);
  EXPECT_NEAR(body.V.col(2).minCoeff(), 0.0, 1e-12);
  const double clearance = design::EmbeddingOptions{}.clearance_m;
  for (const auto& l : r.links) {
    if (l.kind == "torso") {
      for (int i = 0; i < 8; ++i) {
        const Vec3 c =
            l.midW() + 0.5 * Vec3((i & 1 ? 1 : -1) * l.length_m, (i & 2 ? 1 : -1) * l.width_m,
                                  (i & 4 ? 1 : -1) * l.height_m);
        EXPECT_TRUE(test::insideByParity(body, c)) << "torso corner " << i;
      }
      continue;
    }
    // Every link's centre line is inside the body. The cow's lower legs are thin (at a 0.45 m
    // body, 2-8 mm in radius (the skeletal line's own surface distance): thinner than skin plus
    // clearance, so there the embedding can only keep the line inside, narrow the link to
    // the minimum width and say so.
    const double depth = minDepth(body, l.startW(), l.endW());
    EXPECT_GT(depth, 0.0) << l.name;
    if (l.kind == "leg" && l.leg_link_index < 2) EXPECT_GT(depth, clearance) << l.name;
    if (depth < clearance) {
      const std::string half = l.leg.rfind("front", 0) == 0 ? "front " : "rear ";
      const std::string link = l.name.substr(l.leg.size() + 1);
      bool noted = false;
      for (const auto& n : r.embedding->notes) noted |= n.rfind(half + link, 0) == 0;
      EXPECT_TRUE(noted) << l.name << " at " << depth << " m from the surface is not reported";
    }
  }
  // Servo fit: every leg servo below the hip sits where the body is at least the servo's
  // half-diagonal plus skin and clearance deep, or a note says it could not.
  Vec3 m = r.motor.size_m;
  std::sort(m.data(), m.data() + 3);
  const double need = 0.5 * std::hypot(m[0], m[1]) + r.skin.thickness_m + clearance;
  for (const auto& l : r.links) {
    if (l.kind != "leg" || !l.motor || l.leg_link_index == 0) continue;
    const double depth = minDepth(body, l.p_WJ, l.p_WJ, 2);
    bool noted = false;
    for (const auto& n : r.embedding->notes)
      noted |= n.find("does not fit") != std::string::npos ||
               n.find("found no point") != std::string::npos;
    if (!noted) EXPECT_GT(depth, 0.9 * need) << l.joint_name << " servo";
  }
  EXPECT_NEAR(r.skeletonMassKg() + r.skin_mass_estimate_kg, r.total_mass_kg, 1e-9);
}

TEST(TemplateEmbedding, LizardTailAndNeckChainsFollowTheirBranches) {
  const TriMesh body = io::readMesh(kRobots / "lizard" / "body.obj");
  const design::SkeletalLine line = design::extractSkeletalLine(body);
  const auto tpl = design::loadSkeletonTemplate(kRobots / "templates" / "template2.toml");
  const design::EmbeddedSkeleton e = design::embedTemplate(tpl, body, line, {});
  ASSERT_TRUE(e.tail.has_value());
  ASSERT_TRUE(e.neck.has_value());
  EXPECT_EQ(e.tail->lengths_m.size(), 3u);
  EXPECT_EQ(e.neck->lengths_m.size(), 1u);
  EXPECT_LT(e.tail->direction.x(), -0.5) << "the tail points backward";
  EXPECT_GT(e.neck->direction.x(), 0.0) << "the neck points forward";
  // Chains start beyond the torso box and stay inside the body.
  EXPECT_LE(e.tail->root_m.x(), -0.5 * e.torso_size_m.x() + 1e-9);
  EXPECT_GE(e.neck->root_m.x(), 0.5 * e.torso_size_m.x() - 1e-9);
  for (const auto* ch : {&*e.tail, &*e.neck}) {
    Vec3 p = e.p_WTorso + ch->root_m;
    for (double len : ch->lengths_m) {
      const Vec3 q = p + len * ch->direction;
      EXPECT_GT(minDepth(body, p, q), 0.0);
      p = q;
    }
  }
}
