// Tests of the Bullet 3.24 peer simulation (tests/peers): mesh helpers, kinematic conventions,
// ground contact, anchored skin on a leg, and a stiffness probe whose table goes to the CI log.
#include "peers/bullet_peer.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include "core/error.h"
#include "peers/bullet_peer_inputs.h"
#include "peers/peer_meshes.h"

// tests/physics/deps.cmake defines SKINBOT_HAVE_BULLET_PEER when Bullet (libbullet-dev) is found.
#ifndef SKINBOT_HAVE_BULLET_PEER
TEST(BulletPeer, NeedsBullet) {
  GTEST_SKIP() << "Bullet (libbullet-dev) not found at configure time";
}
#else

namespace skinbot::peers {
namespace {

using physics::multibody::Link;
using physics::multibody::Model;

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.81;

double tetVolume(const TetMesh& m, int t) {
  Mat3 D;
  for (int k = 0; k < 3; ++k) D.col(k) = (m.V.row(m.T(t, k + 1)) - m.V.row(m.T(t, 0))).transpose();
  return D.determinant() / 6.0;
}

double totalVolume(const TetMesh& m) {
  double v = 0;
  for (int t = 0; t < m.numTets(); ++t) v += tetVolume(m, t);
  return v;
}

/// A fixed-base root with nothing else: for skin-only scenes.
Model rootOnly(bool floating, double mass = 1.0) {
  Model m;
  m.floating_base = floating;
  Link root;
  root.name = "root";
  root.mass_kg = mass;
  root.I_Com_L = Mat3::Identity() * 1e-3 * mass;
  m.links.push_back(root);
  return m;
}

/// Fixed-base two-link leg hanging from the hip at z = 0.5 m: thigh 0.2 m, shin 0.2 m, both
/// revolute about y, links along -z at zero angles.
Model twoLinkLeg() { return fixedTwoLinkLeg(0.5); }

/// Sleeve around the two-link leg from just below the hip to just above the foot; the knee is at
/// its axial middle.
SleeveSpec legSleeve(int n_around, int n_radial, int n_along) {
  SleeveSpec s;
  s.p_start = Vec3(0, 0, 0.48);
  s.p_end = Vec3(0, 0, 0.12);
  s.inner_radius_m = 0.02;
  s.outer_radius_m = 0.035;
  s.n_around = n_around;
  s.n_radial = n_radial;
  s.n_along = n_along;
  return s;
}

/// Inner-surface vertices of the upper 40 % glued to the thigh, of the lower 40 % to the shin.
std::vector<std::pair<int, int> > legGlue(const SleeveSpec& s) {
  std::vector<std::pair<int, int> > glue;
  for (int v : sleeveInnerVertices(s, 0.0, 0.4)) glue.emplace_back(v, 1);
  for (int v : sleeveInnerVertices(s, 0.6, 1.0)) glue.emplace_back(v, 2);
  return glue;
}

/// Independent forward kinematics from the Model conventions (model.h): X_WL for every link.
void modelKinematics(const Model& m, const VecX& q, std::vector<Mat3>* R, std::vector<Vec3>* p) {
  R->assign(m.links.size(), Mat3::Identity());
  p->assign(m.links.size(), Vec3::Zero());
  if (m.floating_base) {
    (*p)[0] = q.head<3>();
    (*R)[0] = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
  }
  for (int i = 1; i < m.numLinks(); ++i) {
    const Link& l = m.links[static_cast<size_t>(i)];
    const double angle = q[m.jointQIndex(i - 1)];
    const Mat3 R_JL = Eigen::AngleAxisd(angle, l.axis_J.normalized()).toRotationMatrix();
    const auto pi = static_cast<size_t>(l.parent);
    (*R)[static_cast<size_t>(i)] = (*R)[pi] * l.R_PJ * R_JL;
    (*p)[static_cast<size_t>(i)] = (*p)[pi] + (*R)[pi] * l.p_PJ;
  }
}

// ---------------------------------------------------------------------------------------------
// Mesh helpers

TEST(PeerMeshes, TetBoxIsPositiveAndFillsTheBox) {
  const TetMesh box = makeTetBox(3, 4, 5, Vec3(0.3, 0.2, 0.1), Vec3(1, 2, 3));
  EXPECT_EQ(box.numVertices(), 4 * 5 * 6);
  EXPECT_EQ(box.numTets(), 6 * 3 * 4 * 5);
  for (int t = 0; t < box.numTets(); ++t) ASSERT_GT(tetVolume(box, t), 0) << "tet " << t;
  EXPECT_NEAR(totalVolume(box), 0.3 * 0.2 * 0.1, 1e-15);
  EXPECT_NEAR(box.V.col(0).minCoeff(), 1.0, 1e-15);
  EXPECT_NEAR(box.V.col(2).maxCoeff(), 3.1, 1e-15);
  EXPECT_THROW(makeTetBox(0, 1, 1, Vec3::Ones(), Vec3::Zero()), Error);
}

TEST(PeerMeshes, SleeveVolumeMatchesThePolygonalAnnulus) {
  const SleeveSpec s = legSleeve(12, 2, 5);
  const TetMesh m = makeSleeve(s);
  EXPECT_EQ(m.numVertices(), 12 * 3 * 6);
  for (int t = 0; t < m.numTets(); ++t) ASSERT_GT(tetVolume(m, t), 0) << "tet " << t;
  // Straight-sided cells: the cross-section is a regular 12-gon annulus.
  const double n = s.n_around;
  const double area = 0.5 * n * std::sin(2 * kPi / n) *
                      (s.outer_radius_m * s.outer_radius_m - s.inner_radius_m * s.inner_radius_m);
  EXPECT_NEAR(totalVolume(m), area * 0.36, 1e-12);
  const std::vector<int> inner = sleeveInnerVertices(s, 0.0, 1.0);
  EXPECT_EQ(inner.size(), 12u * 6u);
  for (int v : inner) EXPECT_NEAR(Vec2(m.V(v, 0), m.V(v, 1)).norm(), s.inner_radius_m, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Material mapping and explicit step bound

TEST(BulletPeerInputs, SnhEnergyIsZeroAtRestRotationInvariantAndLinearizesToLame) {
  const double E = 2e6, nu = 0.46;
  const BulletSnhParameters p = bulletSnhParameters(E, nu);
  const double mu = E / (2 * (1 + nu)), lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
  EXPECT_NEAR(bulletSnhEnergyDensity(p, Mat3::Identity()), 0.0, 1e-9 * E);
  const Mat3 R = Eigen::AngleAxisd(0.8, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  EXPECT_NEAR(bulletSnhEnergyDensity(p, R), 0.0, 1e-9 * E);
  Mat3 eps;
  eps << 3, 1, -2, 1, -1, 0.5, -2, 0.5, 2;
  eps *= 1e-5;  // small symmetric strain
  const double linear = mu * eps.squaredNorm() + 0.5 * lambda * eps.trace() * eps.trace();
  EXPECT_NEAR(bulletSnhEnergyDensity(p, Mat3::Identity() + eps) / linear, 1.0, 1e-3);
  // Rotating the strained state changes nothing (frame indifference), up to the round-off of
  // a density that is a difference of O(E) terms.
  EXPECT_NEAR(bulletSnhEnergyDensity(p, R * (Mat3::Identity() + eps)),
              bulletSnhEnergyDensity(p, Mat3::Identity() + eps), 1e-6 * linear);
}

TEST(BulletPeerInputs, ExplicitStableStepIsTheCflBoundOfTheSmallestTet) {
  // Kuhn tets of a cube of edge a have smallest altitude a / sqrt(2).
  const TetMesh box = makeTetBox(4, 4, 4, Vec3(0.1, 0.1, 0.1), Vec3::Zero());
  BulletPeerOptions opt;
  opt.youngs_modulus_pa = 1e5;
  opt.poisson_ratio = 0.45;
  const double M = 1e5 * 0.55 / (1.45 * 0.1);  // P-wave modulus (Pa)
  const double expected = 0.4 * (0.025 / std::sqrt(2.0)) / std::sqrt(M / opt.density_kg_m3);
  EXPECT_NEAR(bulletExplicitStableStep(box, opt), expected, 1e-12 * expected);
  BulletPeerOptions stiff = opt;
  stiff.youngs_modulus_pa = 1e7;
  EXPECT_NEAR(bulletExplicitStableStep(box, stiff), expected / 10, 1e-12 * expected);
}

// ---------------------------------------------------------------------------------------------
// Construction and conventions

TEST(BulletPeer, LinkPosesFollowTheModelConventions) {
  // Floating base, tilted root, joint frames rotated, axes not aligned, full inertia tensors:
  // Bullet's COM principal frames must map back to skinbot's link frames exactly.
  Model m = rootOnly(true, 2.0);
  m.links[0].p_LCom = Vec3(0.01, -0.02, 0.03);
  m.links[0].I_Com_L << 3e-3, 4e-4, 0, 4e-4, 2e-3, 1e-4, 0, 1e-4, 1e-3;
  Link a;
  a.parent = 0;
  a.p_PJ = Vec3(0.1, 0.05, -0.02);
  a.R_PJ = Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  a.axis_J = Vec3(0.3, 1.0, -0.2).normalized();
  a.mass_kg = 0.4;
  a.p_LCom = Vec3(0.02, 0.0, -0.08);
  a.I_Com_L << 2e-3, -3e-4, 1e-4, -3e-4, 1e-3, 0, 1e-4, 0, 5e-4;
  m.links.push_back(a);
  Link b = a;
  b.parent = 1;
  b.p_PJ = Vec3(0.0, 0.01, -0.16);
  b.R_PJ = Eigen::AngleAxisd(-0.7, Vec3::UnitX()).toRotationMatrix();
  b.axis_J = Vec3::UnitZ();
  m.links.push_back(b);
  Link c = a;  // second child of the root
  c.parent = 0;
  c.p_PJ = Vec3(-0.1, 0.05, -0.02);
  m.links.push_back(c);

  VecX q0(7 + 3);
  const Eigen::Quaterniond quat(Eigen::AngleAxisd(0.3, Vec3(0.2, -1, 0.5).normalized()));
  q0 << 0.1, -0.2, 0.6, quat.w(), quat.x(), quat.y(), quat.z(), 0.5, -1.1, 0.25;
  const TetMesh skin = makeTetBox(1, 1, 1, Vec3(0.05, 0.05, 0.05), Vec3(0.0, 0.0, 0.4));
  BulletPeerOptions opt;
  opt.ground = false;
  BulletPeer peer(m, q0, skin, {{0, 3}}, opt);

  std::vector<Mat3> R;
  std::vector<Vec3> p;
  modelKinematics(m, q0, &R, &p);
  for (int i = 0; i < m.numLinks(); ++i) {
    Mat3 R_WL;
    Vec3 p_WL;
    peer.linkPose(i, &R_WL, &p_WL);
    EXPECT_LT((R_WL - R[static_cast<size_t>(i)]).norm(), 1e-12) << "link " << i;
    EXPECT_LT((p_WL - p[static_cast<size_t>(i)]).norm(), 1e-12) << "link " << i;
  }
  const VecX q = peer.generalizedPositions();
  const double sign = q[3] * q0[3] < 0 ? -1.0 : 1.0;  // q and -q are the same rotation
  EXPECT_LT((q.head<3>() - q0.head<3>()).norm(), 1e-12);
  EXPECT_LT((sign * q.segment<4>(3) - q0.segment<4>(3)).norm(), 1e-12);
  EXPECT_LT((peer.jointAngles() - q0.tail<3>()).norm(), 1e-12);
  EXPECT_LT(peer.lastReport().glue_drift_max_m, 1e-12);
}

TEST(BulletPeer, RejectsBadInputWithAnError) {
  const Model m = rootOnly(false);
  const TetMesh box = makeTetBox(1, 1, 1, Vec3::Ones() * 0.1, Vec3(0, 0, 0.1));
  const BulletPeerOptions ok;
  EXPECT_THROW(BulletPeer(m, VecX::Zero(3), box, {}, ok), Error);  // q0 has nq() = 0 entries
  TetMesh flipped = box;
  std::swap(flipped.T(0, 1), flipped.T(0, 2));
  EXPECT_THROW(BulletPeer(m, VecX(0), flipped, {}, ok), Error);
  EXPECT_THROW(BulletPeer(m, VecX(0), box, {{0, 1}}, ok), Error);  // no link 1
  EXPECT_THROW(BulletPeer(m, VecX(0), box, {{0, 0}, {0, 0}}, ok), Error);
  BulletPeerOptions bad;
  bad.poisson_ratio = 0.5;
  EXPECT_THROW(BulletPeer(m, VecX(0), box, {}, bad), Error);
  try {
    bad = ok;
    bad.dt_s = -1;
    BulletPeer peer(m, VecX(0), box, {}, bad);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("dt_s"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// Dynamics

TEST(BulletPeer, SoftBoxDroppedOnTheGroundComesToRest) {
  // 10 cm box, 4x4x4 cells, E = 1e5 Pa, released 5 cm above the ground.
  BulletPeerOptions opt;
  opt.youngs_modulus_pa = 1e5;
  opt.poisson_ratio = 0.45;
  opt.damping = 2e-3;  // the box does not rotate, so Bullet's damping only damps strain rates
  const TetMesh box = makeTetBox(4, 4, 4, Vec3(0.1, 0.1, 0.1), Vec3(-0.05, -0.05, 0.05));
  BulletPeer peer(rootOnly(false), VecX(0), box, {}, opt);
  double worst_pen = 0;
  while (peer.time() < 1.0 - 1e-9) {
    peer.step();
    ASSERT_FALSE(peer.blewUp()) << peer.blowUpReason();
    worst_pen = std::max(worst_pen, peer.lastReport().penetration_max_m);
  }
  const BulletStepReport& r = peer.lastReport();
  const MatX3 X = peer.skinPositions();
  std::cout << "[bullet peer] box drop E=1e5: substeps " << peer.substeps() << ", penetration "
            << r.penetration_max_m << " m (worst " << worst_pen << "), KE " << r.kinetic_energy_j
            << " J, " << 1e3 * r.seconds << " ms/step\n";
  EXPECT_TRUE(r.finite);
  EXPECT_LT(r.penetration_max_m, 5e-3);
  EXPECT_LT(worst_pen, 5e-3);
  EXPECT_LT(r.kinetic_energy_j, 1e-6);          // at rest
  EXPECT_NEAR(X.col(2).minCoeff(), 0.0, 5e-3);  // on the ground, not hovering
  // Under its own weight it sags a little but keeps its height to within 2 %.
  EXPECT_NEAR(X.col(2).maxCoeff() - X.col(2).minCoeff(), 0.1, 2e-3);
  // Gravity energy of the lumped skin masses (the fixed root sits at z = 0).
  VecX node_mass = VecX::Zero(box.numVertices());
  for (int t = 0; t < box.numTets(); ++t)
    for (int k = 0; k < 4; ++k) node_mass[box.T(t, k)] += opt.density_kg_m3 * tetVolume(box, t) / 4;
  EXPECT_NEAR(node_mass.sum(), opt.density_kg_m3 * 1e-3, 1e-12);
  EXPECT_NEAR(r.potential_energy_j - r.elastic_energy_j, kG * node_mass.dot(X.col(2)), 1e-9);
}

TEST(BulletPeer, FloatingBodyWithGluedSkinFallsFreely) {
  // A floating root with a skin glued at its top face falls as one body: its COM follows
  // z = -g t^2 / 2 up to the symplectic-Euler offset g dt t / 2, and the skin stays unstrained.
  const Model m = rootOnly(true, 1.0);
  VecX q0(7);
  q0 << 0, 0, 1.0, 1, 0, 0, 0;
  const TetMesh box = makeTetBox(2, 2, 2, Vec3(0.1, 0.1, 0.1), Vec3(-0.05, -0.05, 0.9));
  std::vector<std::pair<int, int> > glue;
  for (int v = 0; v < box.numVertices(); ++v)
    if (box.V(v, 2) > 1.0 - 1e-12) glue.emplace_back(v, 0);
  BulletPeerOptions opt;
  opt.ground = false;
  BulletPeer peer(m, q0, box, glue, opt);
  for (int i = 0; i < 40; ++i) peer.step();
  ASSERT_FALSE(peer.blewUp()) << peer.blowUpReason();
  const double t = peer.time();
  const double z = peer.generalizedPositions()[2];
  EXPECT_NEAR(z, 1.0 - 0.5 * kG * t * t, 0.5 * kG * opt.dt_s * t + 1e-6);
  EXPECT_LT(peer.lastReport().elastic_energy_j, 1e-9);
  EXPECT_LT(peer.lastReport().glue_presnap_drift_max_m, 1e-6);
}

TEST(BulletPeer, FullyGluedSkinMakesARigidCompoundPendulum) {
  // Every skin node glued to a pendulum link: the anchors must pass the skin's weight and
  // inertia to the multibody, so the small-amplitude period is 2 pi sqrt(I_O / (m g d)).
  Model m = rootOnly(false);
  Link l;
  l.parent = 0;
  l.axis_J = Vec3::UnitY();
  l.mass_kg = 0.5;
  l.p_LCom = Vec3(0, 0, -0.2);
  l.I_Com_L = Mat3::Identity() * 5e-4;
  m.links.push_back(l);
  const double a = 0.1;  // skin cube edge (m), centred on the link COM
  const TetMesh box = makeTetBox(3, 3, 3, Vec3(a, a, a), Vec3(-a / 2, -a / 2, -0.2 - a / 2));
  std::vector<std::pair<int, int> > glue;
  for (int v = 0; v < box.numVertices(); ++v) glue.emplace_back(v, 1);
  BulletPeerOptions opt;
  opt.ground = false;
  const double tilt = 0.1;  // gravity tilted: the pendulum starts 0.1 rad from equilibrium
  opt.gravity = Vec3(-kG * std::sin(tilt), 0, -kG * std::cos(tilt));
  BulletPeer peer(m, VecX::Zero(1), box, glue, opt);
  const double ms = opt.density_kg_m3 * a * a * a;
  const double I_O = l.I_Com_L(1, 1) + l.mass_kg * 0.04 + ms * (a * a / 6.0 + 0.04);
  const double period = 2 * kPi * std::sqrt(I_O / ((l.mass_kg + ms) * kG * 0.2));
  // Time of the first two upward crossings of the equilibrium angle.
  std::vector<double> crossings;
  double prev = -tilt;
  while (peer.time() < 2.5 * period && crossings.size() < 2) {
    peer.step();
    ASSERT_FALSE(peer.blewUp()) << peer.blowUpReason();
    const double cur = peer.jointAngles()[0] - tilt;
    if (prev < 0 && cur >= 0) crossings.push_back(peer.time() - opt.dt_s * cur / (cur - prev));
    prev = cur;
  }
  ASSERT_EQ(crossings.size(), 2u);
  const double measured = crossings[1] - crossings[0];
  std::cout << "[bullet peer] glued pendulum: period " << measured << " s, rigid-body theory "
            << period << " s\n";
  EXPECT_NEAR(measured, period, 0.01 * period + opt.dt_s);
}

TEST(BulletPeer, JointLimitsOfTheModelHold) {
  // A passive pendulum released 0.5 rad from equilibrium, limited to [-0.1, 0.2] rad.
  Model m = rootOnly(false);
  Link l;
  l.parent = 0;
  l.axis_J = Vec3::UnitY();
  l.mass_kg = 0.5;
  l.p_LCom = Vec3(0, 0, -0.2);
  l.I_Com_L = Mat3::Identity() * 5e-4;
  l.lower_rad = -0.1;
  l.upper_rad = 0.2;
  m.links.push_back(l);
  const TetMesh box = makeTetBox(1, 1, 1, Vec3(0.04, 0.04, 0.04), Vec3(-0.02, -0.02, -0.22));
  std::vector<std::pair<int, int> > glue;
  for (int v = 0; v < box.numVertices(); ++v) glue.emplace_back(v, 1);
  BulletPeerOptions opt;
  opt.ground = false;
  opt.gravity = Vec3(-kG * std::sin(0.5), 0, -kG * std::cos(0.5));
  BulletPeer peer(m, VecX::Zero(1), box, glue, opt);
  double q_max = 0;
  for (int i = 0; i < 100; ++i) {
    peer.step();
    ASSERT_FALSE(peer.blewUp()) << peer.blowUpReason();
    q_max = std::max(q_max, peer.jointAngles()[0]);
  }
  EXPECT_GT(q_max, 0.15);        // it did swing up to the limit ...
  EXPECT_LT(q_max, 0.2 + 0.01);  // ... and no further than Bullet's limit slop
}

TEST(BulletPeer, SkinnedLegHeldStillKeepsGlueDriftBounded) {
  // Two-link leg with a one-cell-thick sleeve anchored to thigh and shin; gravity tilted 0.5 rad
  // so the servos must hold load. PD joint servos hold the zero pose for 0.25 s.
  const Model m = twoLinkLeg();
  const SleeveSpec s = legSleeve(12, 1, 10);
  const TetMesh sleeve = makeSleeve(s);
  BulletPeerOptions opt;
  opt.ground = false;
  opt.youngs_modulus_pa = 1e5;
  opt.poisson_ratio = 0.45;
  opt.gravity = Vec3(-kG * std::sin(0.5), 0, -kG * std::cos(0.5));
  BulletPeer peer(m, VecX::Zero(2), sleeve, legGlue(s), opt);
  peer.setJointTargets(VecX::Zero(2), 50.0, 2.0);
  double drift = 0, presnap = 0, e_max_gain = 0;
  const double e0 = peer.lastReport().kinetic_energy_j + peer.lastReport().potential_energy_j;
  double seconds = 0;
  int steps = 0;
  while (peer.time() < 0.25 - 1e-9) {
    peer.step();
    ASSERT_FALSE(peer.blewUp()) << peer.blowUpReason();
    const BulletStepReport& r = peer.lastReport();
    drift = std::max(drift, r.glue_drift_max_m);
    presnap = std::max(presnap, r.glue_presnap_drift_max_m);
    e_max_gain = std::max(e_max_gain, r.kinetic_energy_j + r.potential_energy_j - e0);
    seconds += r.seconds;
    ++steps;
  }
  const VecX q = peer.jointAngles();
  std::cout << "[bullet peer] held leg (" << peer.numSkinNodes() << " nodes, E=1e5, "
            << peer.substeps() << " substeps): glue drift after snap " << drift
            << " m, before snap " << presnap << " m, max energy gain " << e_max_gain << " J, q = ("
            << q[0] << ", " << q[1] << ") rad, " << 1e3 * seconds / steps << " ms/step\n";
  EXPECT_LT(drift, 1e-9);                   // Bullet snaps anchored nodes onto their anchors
  EXPECT_LT(presnap, 1e-5);                 // the velocity-level anchor solve itself stays tight
  EXPECT_LT(q.cwiseAbs().maxCoeff(), 0.1);  // held near the target against the skin's weight
  EXPECT_LT(e_max_gain, 1e-3);              // the servo only removes energy
  EXPECT_LT(peer.lastReport().max_node_speed_mps, 0.5);
}

// ---------------------------------------------------------------------------------------------
// Stiffness probe: where Bullet runs and where it fails, printed for the CI log.

struct ProbeResult {
  std::string outcome;  // ok | frozen | blew up ... | energy gain ... | sinks ...
  int substeps = 0;
  double ms_per_step = 0;
};

/// Checks that blewUp() agrees with the state: a non-finite value or a node faster than 100 m/s
/// or farther than 10 m from rest must have been flagged, and a flagged run must say why.
void expectBlowUpDetectedCorrectly(const BulletPeer& peer, const MatX3& rest,
                                   const std::string& what) {
  const MatX3 X = peer.skinPositions(), V = peer.skinVelocities();
  bool bad = !X.allFinite() || !V.allFinite();
  for (int v = 0; v < X.rows() && !bad; ++v)
    bad = V.row(v).norm() > 100.0 || (X.row(v) - rest.row(v)).norm() > 10.0;
  if (bad) EXPECT_TRUE(peer.blewUp()) << what << ": state is blown up but blewUp() is false";
  if (peer.blewUp()) {
    const std::string& why = peer.blowUpReason();
    EXPECT_NE(why.find("step "), std::string::npos) << what << ": " << why;
    // A skin-node verdict must be visible in the state (link verdicts are checked by Bullet's
    // link velocities, which this test does not read).
    if (why.find("skin node") != std::string::npos)
      EXPECT_TRUE(bad) << what << ": blewUp() says '" << why << "' but the skin state is sane";
  } else {
    EXPECT_TRUE(peer.blowUpReason().empty()) << what;
  }
}

std::string blewUpAt(const BulletPeer& peer) {
  std::ostringstream s;
  s << "blew up at t=" << peer.time() << " s";
  return s.str();
}

/// A 4x4x4 soft box dropped from 5 cm for 0.25 s.
ProbeResult probeDrop(BulletPeerOptions opt) {
  const TetMesh box = makeTetBox(4, 4, 4, Vec3(0.1, 0.1, 0.1), Vec3(-0.05, -0.05, 0.05));
  BulletPeer peer(rootOnly(false), VecX(0), box, {}, opt);
  ProbeResult r;
  r.substeps = peer.substeps();
  double seconds = 0, z_at_50ms = 0.1;
  int steps = 0;
  while (peer.time() < 0.25 - 1e-9 && !peer.blewUp()) {
    peer.step();
    seconds += peer.lastReport().seconds;
    ++steps;
    if (std::abs(peer.time() - 0.05) < 1e-9) z_at_50ms = peer.skinPositions().col(2).mean();
  }
  r.ms_per_step = 1e3 * seconds / steps;
  expectBlowUpDetectedCorrectly(peer, box.V, "drop");
  const double free_fall = 0.5 * kG * 0.05 * 0.05;  // 12 mm in the first 50 ms
  if (peer.blewUp())
    r.outcome = blewUpAt(peer);
  else if (0.1 - z_at_50ms < 0.1 * free_fall)
    r.outcome = "frozen";
  else if (peer.lastReport().penetration_max_m > 5e-3)
    r.outcome = "sinks " + std::to_string(1e3 * peer.lastReport().penetration_max_m) + " mm";
  else
    r.outcome = "ok";
  return r;
}

/// A 3x3x3 skin box glued at its middle layer to a passive pendulum, released 0.5 rad from
/// equilibrium, for 0.25 s: total energy must not grow.
ProbeResult probePendulum(BulletPeerOptions opt) {
  Model m = rootOnly(false);
  Link l;
  l.parent = 0;
  l.axis_J = Vec3::UnitY();
  l.mass_kg = 0.5;
  l.p_LCom = Vec3(0, 0, -0.2);
  l.I_Com_L = Mat3::Identity() * 5e-4;
  m.links.push_back(l);
  const TetMesh box = makeTetBox(3, 3, 3, Vec3(0.1, 0.1, 0.1), Vec3(-0.05, -0.05, -0.25));
  std::vector<std::pair<int, int> > glue;
  for (int v = 0; v < box.numVertices(); ++v)
    if (std::abs(box.V(v, 2) + 0.2 + 0.05 / 3) < 1e-9 ||
        std::abs(box.V(v, 2) + 0.2 - 0.05 / 3) < 1e-9)
      glue.emplace_back(v, 1);
  opt.ground = false;
  opt.gravity = Vec3(-kG * std::sin(0.5), 0, -kG * std::cos(0.5));
  BulletPeer peer(m, VecX::Zero(1), box, glue, opt);
  ProbeResult r;
  r.substeps = peer.substeps();
  const double e0 = peer.lastReport().kinetic_energy_j + peer.lastReport().potential_energy_j;
  double seconds = 0, gain = 0, q_at_50ms = 0;
  int steps = 0;
  while (peer.time() < 0.25 - 1e-9 && !peer.blewUp()) {
    peer.step();
    const BulletStepReport& s = peer.lastReport();
    seconds += s.seconds;
    ++steps;
    gain = std::max(gain, s.kinetic_energy_j + s.potential_energy_j - e0);
    if (std::abs(peer.time() - 0.05) < 1e-9) q_at_50ms = peer.jointAngles()[0];
  }
  r.ms_per_step = 1e3 * seconds / steps;
  expectBlowUpDetectedCorrectly(peer, box.V, "pendulum");
  // Free swing: about 0.5 * (g sin 0.5 / 0.2) * t^2 = 0.03 rad after 50 ms.
  if (peer.blewUp())
    r.outcome = blewUpAt(peer);
  else if (std::abs(q_at_50ms) < 3e-3)
    r.outcome = "frozen";
  else if (gain > 0.01)  // 1 % of the ~1 J swing energy
    r.outcome = "energy gain " + std::to_string(gain) + " J";
  else
    r.outcome = "ok";
  return r;
}

TEST(BulletPeer, StiffnessProbeTable) {
  struct Mode {
    const char* name;
    bool implicit;
    bool projection;
  };
  const Mode modes[] = {{"explicit", false, true},
                        {"implicit+projection", true, true},
                        {"implicit+lagrange", true, false}};
  std::cout << "[bullet peer probe] nu=0.46, damping=0, dt=5 ms; drop = 4x4x4 box on ground, "
               "pendulum = skin glued to a swinging link\n";
  for (const double E : {1e5, 1e6, 1e7, 9e7}) {
    for (const Mode& mode : modes) {
      BulletPeerOptions opt;
      opt.youngs_modulus_pa = E;
      opt.poisson_ratio = 0.46;
      opt.dt_s = 0.005;
      opt.damping = 0.0;
      opt.implicit = mode.implicit;
      opt.use_projection = mode.projection;
      const ProbeResult drop = probeDrop(opt);
      const ProbeResult pend = probePendulum(opt);
      char line[320];
      std::snprintf(line, sizeof line,
                    "[bullet peer probe] E=%-6.0e dt=5ms %-20s substeps=%-4d drop: %-24s "
                    "(%.1f ms/step) pendulum: %-24s (%.1f ms/step)",
                    E, mode.name, drop.substeps, drop.outcome.c_str(), drop.ms_per_step,
                    pend.outcome.c_str(), pend.ms_per_step);
      std::cout << line << std::endl;
      // The configured peer (explicit with automatic substeps) must run at every stiffness;
      // the implicit modes are only recorded.
      if (!mode.implicit) {
        EXPECT_EQ(drop.outcome, "ok") << "E=" << E;
        EXPECT_EQ(pend.outcome, "ok") << "E=" << E;
      }
    }
  }
}

}  // namespace
}  // namespace skinbot::peers

#endif  // SKINBOT_HAVE_BULLET_PEER
