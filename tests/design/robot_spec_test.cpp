#include "design/robot_spec.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/error.h"
#include "design/body_shape.h"
#include "design/design_invariance.h"
#include "design/made_quadruped.h"
#include "io/mesh_io.h"
#include "mesh/mesh_check.h"

using namespace skinbot;
namespace fs = std::filesystem;

namespace {
design::RobotSpec builtin(const std::string& name) {
  return design::loadRobot(fs::path(SKINBOT_SOURCE_DIR) / "robots" / name / "robot.toml");
}
}  // namespace

struct RobotCase {
  const char* name;
  int motor_joints;
  double weight_kg;
};

class BuiltinRobot : public ::testing::TestWithParam<RobotCase> {};

TEST_P(BuiltinRobot, MatchesTheSeedPaperFigures) {
  const RobotCase c = GetParam();
  const design::RobotSpec r = builtin(c.name);
  EXPECT_EQ(r.numMotorJoints(), c.motor_joints);
  // Weight = skeleton (printed parts, servos, payload) + skin estimate.
  EXPECT_NEAR(r.skeletonMassKg() + r.skin_mass_estimate_kg, c.weight_kg, 1e-9);
  for (const auto& l : r.links) {
    EXPECT_GT(l.mass_kg, 0) << l.name;
    EXPECT_GT(l.I_Com_W.ldlt().vectorD().minCoeff(), 0) << l.name << " inertia not SPD";
    if (l.parent >= 0) EXPECT_LT(l.parent, &l - r.links.data());
  }
  EXPECT_GE(r.links[0].payload_mass_kg, 0.0);
}

TEST_P(BuiltinRobot, FeetStandOnTheGroundAtRest) {
  const design::RobotSpec r = builtin(GetParam().name);
  double min_z = 1e9;
  int feet = 0;
  for (const auto& l : r.links) {
    if (l.kind != "leg") continue;
    min_z = std::min(min_z, l.endW().z());
    const bool last = r.linkIndex(l.leg + "_" + l.name.substr(l.leg.size() + 1)) >= 0 &&
                      std::none_of(r.links.begin(), r.links.end(),
                                   [&](const auto& c) { return c.parent == &l - r.links.data(); });
    if (!last) continue;
    ++feet;  // every foot tip stands on its sole, not only the lowest one
    EXPECT_NEAR(l.endW().z(), r.skin.foot_thickness_m, 1e-12) << l.name;
  }
  EXPECT_EQ(feet, 4);
  EXPECT_NEAR(min_z, r.skin.foot_thickness_m, 1e-12);
}

TEST_P(BuiltinRobot, BodyMeshIsWatertightAndHasTheDeclaredSize) {
  const design::RobotSpec r = builtin(GetParam().name);
  const mesh::MeshReport rep = mesh::checkMesh(r.body_mesh);
  EXPECT_TRUE(rep.watertight()) << ::testing::PrintToString(rep.problems());
  EXPECT_EQ(rep.components, 1);
  EXPECT_EQ(rep.euler_characteristic, 2) << "body should be a sphere topologically";
  ASSERT_TRUE(r.body.declared_size_m.has_value());
  const Vec3 size = rep.bbox_max - rep.bbox_min;
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(size[k] / (*r.body.declared_size_m)[k], 1.0, 0.03) << "axis " << k;
  EXPECT_NEAR(rep.bbox_min.z(), 0.0, 2e-5) << "flat soles should sit on the ground";
}

TEST_P(BuiltinRobot, SkeletonLinksLieInsideTheBody) {
  const design::RobotSpec r = builtin(GetParam().name);
  const design::BodyShape shape = design::loadBodyShape(*r.body.shape, r);
  for (const auto& l : r.links) {
    for (double t : {0.0, 0.5, 1.0}) {
      const Vec3 p = l.startW() + t * (l.endW() - l.startW());
      EXPECT_LT(shape.shape.eval(p), 0.0) << l.name << " at t=" << t << " is outside the body";
    }
  }
}

TEST_P(BuiltinRobot, RegeneratingTheShapeReproducesTheCommittedMesh) {
  const design::RobotSpec r = builtin(GetParam().name);
  const design::BodyShape shape = design::loadBodyShape(*r.body.shape, r);
  const TriMesh m = mesh::meshImplicit(shape.shape, shape.meshing);
  ASSERT_EQ(m.numVertices(), r.body_mesh.numVertices())
      << "run `skinbot shape " << GetParam().name << "`";
  ASSERT_EQ(m.numFaces(), r.body_mesh.numFaces());
  // The intake numbers vertices and faces canonically (by position): match the vertices by
  // position (the file keeps 7 digits), then compare the faces as oriented triangles.
  auto key = [](const Eigen::RowVector3d& p) {
    return std::array<long long, 3>{std::llround(p.x() * 1e5), std::llround(p.y() * 1e5),
                                    std::llround(p.z() * 1e5)};
  };
  std::multimap<std::array<long long, 3>, int> cells;
  for (int v = 0; v < r.body_mesh.numVertices(); ++v) cells.emplace(key(r.body_mesh.V.row(v)), v);
  std::vector<int> to(static_cast<size_t>(m.numVertices()), -1);
  double worst = 0;
  for (int v = 0; v < m.numVertices(); ++v) {
    const auto c = key(m.V.row(v));
    double best = 1e-6;  // the nearest file vertex within 1e-6 m (a neighbouring cell too)
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto [lo, hi] = cells.equal_range({c[0] + dx, c[1] + dy, c[2] + dz});
          for (auto it = lo; it != hi; ++it) {
            const double d = (m.V.row(v) - r.body_mesh.V.row(it->second)).cwiseAbs().maxCoeff();
            if (d < best) best = d, to[static_cast<size_t>(v)] = it->second;
          }
        }
    if (to[static_cast<size_t>(v)] >= 0) worst = std::max(worst, best);
  }
  EXPECT_EQ(std::count(to.begin(), to.end(), -1), 0) << "vertices of the shape not in the file";
  EXPECT_LT(worst, 1e-6);
  auto oriented = [](int a, int b, int c) {
    std::array<int, 3> t{a, b, c};
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    return t;
  };
  std::set<std::array<int, 3>> committed, regenerated;
  for (int f = 0; f < m.numFaces(); ++f) {
    committed.insert(oriented(r.body_mesh.F(f, 0), r.body_mesh.F(f, 1), r.body_mesh.F(f, 2)));
    const auto g = [&](int k) { return to[static_cast<size_t>(m.F(f, k))]; };
    regenerated.insert(oriented(g(0), g(1), g(2)));
  }
  EXPECT_EQ(regenerated, committed);
}

INSTANTIATE_TEST_SUITE_P(SeedPaper, BuiltinRobot,
                         ::testing::Values(RobotCase{"beetle", 12, 3.9},
                                           RobotCase{"monster", 16, 11.87},
                                           RobotCase{"lizard", 17, 10.8}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(RobotSpec, MultibodyModelMatchesTheSpec) {
  const design::RobotSpec r = builtin("beetle");
  const auto m = design::toMultibodyModel(r);
  EXPECT_EQ(m.numJoints(), 12);
  EXPECT_EQ(m.nq(), 19);
  EXPECT_NEAR(m.totalMass(), r.skeletonMassKg(), 1e-5);
  for (const auto& l : m.links) EXPECT_NEAR(l.axis_J.norm(), 1.0, 1e-12) << l.name;
}

TEST(RobotSpec, RightLegsMirrorLeftLegs) {
  const design::RobotSpec r = builtin("beetle");
  const int fl = r.linkIndex("front_left_lower_leg"), fr = r.linkIndex("front_right_lower_leg");
  ASSERT_GE(fl, 0);
  ASSERT_GE(fr, 0);
  const auto& a = r.links[fl];
  const auto& b = r.links[fr];
  EXPECT_NEAR(a.p_WJ.y(), -b.p_WJ.y(), 1e-12);
  EXPECT_NEAR(a.p_WJ.x(), b.p_WJ.x(), 1e-12);
  EXPECT_NEAR(a.axis_W.x(), -b.axis_W.x(), 1e-12);
  EXPECT_NEAR(a.p_WCom.y(), -b.p_WCom.y(), 1e-12);
}

TEST(RobotSpec, ResolvesBuiltinNamesAndRejectsUnknown) {
  EXPECT_TRUE(fs::exists(design::resolveRobotFile("beetle", fs::current_path())));
  try {
    design::resolveRobotFile("unicorn", fs::current_path());
    FAIL();
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("unicorn"), std::string::npos);
    EXPECT_NE(msg.find("beetle"), std::string::npos) << "should list the built-in robots";
  }
}

TEST(RobotSpec, BadValuesNameTheKey) {
  const fs::path dir = fs::temp_directory_path() / "skinbot_robot_bad";
  fs::create_directories(dir);
  std::string text = builtin("beetle").file.string();
  std::ifstream in(text);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string toml = ss.str();
  // Wrong type.
  std::string bad = toml;
  bad.replace(bad.find("poisson_ratio = 0.46"), 20, "poisson_ratio = \"x\"");
  bad.replace(
      bad.find("mesh = \"body.obj\""), 17,
      "mesh = \"" + (fs::path(SKINBOT_SOURCE_DIR) / "robots/beetle/body.obj").string() + "\"");
  bad.replace(
      bad.find("shape = \"shape.toml\""), 20,
      "shape = \"" + (fs::path(SKINBOT_SOURCE_DIR) / "robots/beetle/shape.toml").string() + "\"");
  std::ofstream(dir / "robot.toml") << bad;
  try {
    design::loadRobot(dir / "robot.toml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("skin.poisson_ratio"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("expected a number"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// Issue 14 item 3: a body whose legs are too thin for the servo at the stated size is refused,
// naming the legs and joints and the depth there against what the servo needs.
TEST(RobotSpec, RefusesLegsTooThinForTheServo) {
  const fs::path dir = fs::temp_directory_path() / "skinbot_thin_legs";
  fs::create_directories(dir);
  invariance::writeText(dir / "body.obj",
                        invariance::exactObj(invariance::quadruped(0.014, 0.012, 0.2)));
  invariance::BodyKeys keys;
  keys.length_m = 1.0;
  keys.up_axis = "+z";
  keys.forward_axis = "+x";
  const fs::path toml = invariance::writeRobotCopy(
      fs::path(SKINBOT_SOURCE_DIR) / "robots/cow/robot.toml", dir, "body.obj", keys);
  try {
    design::loadRobot(toml);
    ADD_FAILURE() << "a quadruped with 12-14 mm legs loaded with MG995R servos";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    EXPECT_NE(m.find("too thin for the MG995R servo"), std::string::npos) << m;
    EXPECT_NE(m.find("front_left knee"), std::string::npos) << m;
    EXPECT_NE(m.find("refuse_thin_legs = false"), std::string::npos) << m;
  }
  fs::remove_all(dir);
}
