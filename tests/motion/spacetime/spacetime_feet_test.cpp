// Sole descriptions from a robot, and the skin as static extra link mass.
#include "motion/spacetime/spacetime_feet.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "core/error.h"
#include "design/robot_spec.h"
#include "physics/multibody/inverse_dynamics_t.h"
#include "test_gait_plans.h"

namespace skinbot::motion {
namespace {
namespace mb = physics::multibody;

/// Mass, first moment and second moment about the world origin (sum of m (|p|^2 I - p p^T)
/// plus the rotational inertias) of the model at q.
struct Moments {
  double m = 0;
  Vec3 mc = Vec3::Zero();
  Mat3 I_O = Mat3::Zero();
};

Moments moments(const mb::Model& model, const VecX& q) {
  mb::KinematicsT<double> k(model);
  mb::forwardPosesT<double>(model, Vec3(q.head<3>()), Mat3::Identity(),
                            VecX(q.tail(model.numJoints())), k);
  Moments s;
  for (int l = 0; l < model.numLinks(); ++l) {
    const mb::Link& L = model.links[l];
    const Vec3 c = k.p_WCom[l];
    s.m += L.mass_kg;
    s.mc += L.mass_kg * c;
    s.I_O += k.R_WL[l] * L.I_Com_L * k.R_WL[l].transpose() +
             L.mass_kg * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
  }
  return s;
}

TEST(AddSkinMass, TotalMassComAndInertiaIncludeTheSkin) {
  const auto robot =
      design::loadRobot(design::dataDir() / "robots" / "beetle" / "robot.toml", false);
  mb::Model model = design::toMultibodyModel(robot);
  const VecX q = design::restConfiguration(robot);
  const Moments before = moments(model, q);
  // One small random tetrahedron near each link's rest COM, skinned to that link.
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  TetMesh skin;
  const int L = model.numLinks();
  skin.V.resize(4 * L, 3);
  skin.T.resize(L, 4);
  VecXi skinning(4 * L);
  for (int l = 0; l < L; ++l) {
    const Vec3 c = robot.links[l].p_WCom;
    for (int j = 0; j < 4; ++j) {
      skin.V.row(4 * l + j) = (c + Vec3(u(rng), u(rng), u(rng))).transpose();
      skinning(4 * l + j) = l;
      skin.T(l, j) = 4 * l + j;
    }
  }
  const double density = 1100.0;
  const double added = addSkinMass(model, q, skin, skinning, density);
  // Expected: each tet's mass at its vertices (quarter each).
  Moments expect = before;
  double skin_mass = 0;
  for (int t = 0; t < L; ++t) {
    const Vec3 a = skin.V.row(4 * t), b = skin.V.row(4 * t + 1), c = skin.V.row(4 * t + 2),
               d = skin.V.row(4 * t + 3);
    const double m = density * std::abs((b - a).dot((c - a).cross(d - a))) / 6.0;
    skin_mass += m;
    for (const Vec3& p : {a, b, c, d}) {
      expect.m += m / 4;
      expect.mc += m / 4 * p;
      expect.I_O += m / 4 * (p.squaredNorm() * Mat3::Identity() - p * p.transpose());
    }
  }
  ASSERT_GT(skin_mass, 0.0);
  EXPECT_NEAR(added, skin_mass, 1e-15);
  const Moments after = moments(model, q);
  EXPECT_NEAR(after.m, before.m + skin_mass, 1e-12);  // total = skeleton + skin
  EXPECT_NEAR(model.totalMass(), robot.skeletonMassKg() + skin_mass, 1e-5);
  EXPECT_LT((after.mc - expect.mc).norm(), 1e-12);
  EXPECT_LT((after.I_O - expect.I_O).norm(), 1e-12);
  // Link inertias stay symmetric positive definite.
  for (const mb::Link& l : model.links) {
    EXPECT_LT((l.I_Com_L - l.I_Com_L.transpose()).norm(), 1e-15);
    EXPECT_GT(l.I_Com_L.determinant(), 0.0);
  }
}

TEST(AddSkinMass, RejectsAVertexOnAMissingLink) {
  const auto robot =
      design::loadRobot(design::dataDir() / "robots" / "beetle" / "robot.toml", false);
  mb::Model model = design::toMultibodyModel(robot);
  TetMesh skin;
  skin.V = MatX3::Random(4, 3);
  skin.T.resize(1, 4);
  skin.T << 0, 1, 2, 3;
  VecXi skinning(4);
  skinning << 0, 1, 2, 99;
  EXPECT_THROW(addSkinMass(model, design::restConfiguration(robot), skin, skinning, 1000.0), Error);
}

TEST(SpacetimeOptionsFor, TakesTheServoSpeedLimit) {
  auto robot = design::loadRobot(design::dataDir() / "robots" / "beetle" / "robot.toml", false);
  robot.motor.max_speed_rad_s = 3.25;
  EXPECT_EQ(spacetimeOptionsFor(robot).max_speed_rad_s, 3.25);
}

TEST(FeetFromRobot, RestSolesLieOnTheGroundUnderTheFootTips) {
  const auto robot =
      design::loadRobot(design::dataDir() / "robots" / "beetle" / "robot.toml", false);
  const GaitPlan plan = test::makeTestPlan(robot, {});
  const auto feet = feetFromRobot(robot, plan);
  ASSERT_EQ(feet.size(), 4u);
  for (const SpacetimeFoot& f : feet) {
    const Vec3 sole = robot.links[f.link].p_WJ + f.p_LSole;
    EXPECT_NEAR(sole.z(), 0.0, 1e-12);
    EXPECT_LT((sole - robot.links[f.link].endW()).head<2>().norm(), 1e-12);
    EXPECT_GT(f.radius_m, robot.skin.foot_thickness_m);
  }
}

}  // namespace
}  // namespace skinbot::motion

namespace skinbot::motion {
namespace {

TEST(FeetFromDesign, SoleCentreRadiusAndOutlineComeFromThePatches) {
  design::DesignedRobot d;
  d.robot = design::loadRobot(design::dataDir() / "robots" / "beetle" / "robot.toml", false);
  const GaitPlan plan = test::makeTestPlan(d.robot, {});
  // Foot 0 gets a square sole of side 4 cm centred 5 mm in front of its tip, split into two
  // patches; the other feet have none and keep the skeleton's sole.
  const int link = plan.feet[0].foot_link;
  const Vec3 tip = d.robot.links[link].endW();
  const Vec3 centre(tip.x() + 0.005, tip.y(), 0.0);
  d.outer_surface.V.resize(5, 3);
  d.outer_surface.V.row(0) = (centre + Vec3(0.02, 0.02, 0)).transpose();
  d.outer_surface.V.row(1) = (centre + Vec3(-0.02, 0.02, 0)).transpose();
  d.outer_surface.V.row(2) = (centre + Vec3(-0.02, -0.02, 0)).transpose();
  d.outer_surface.V.row(3) = (centre + Vec3(0.02, -0.02, 0)).transpose();
  d.outer_surface.V.row(4) = centre.transpose();
  design::SolePatch a, b;
  a.foot_link = b.foot_link = link;
  a.vertices = {0, 1, 4};
  b.vertices = {2, 3};
  d.soles = {a, b};
  const auto feet = feetFromDesign(d, plan);
  const auto bare = feetFromRobot(d.robot, plan);
  const Vec3 sole = d.robot.links[link].p_WJ + feet[0].p_LSole;
  // Centroid of the five vertices: the centre.
  EXPECT_LT((sole - centre).norm(), 1e-12);
  EXPECT_NEAR(feet[0].radius_m, 0.02 * std::sqrt(2.0), 1e-12);
  EXPECT_EQ(feet[0].outline_m.size(), 5u);
  for (size_t k = 1; k < feet.size(); ++k) {
    EXPECT_EQ(feet[k].p_LSole, bare[k].p_LSole);
    EXPECT_EQ(feet[k].radius_m, bare[k].radius_m);
  }
}

}  // namespace
}  // namespace skinbot::motion
