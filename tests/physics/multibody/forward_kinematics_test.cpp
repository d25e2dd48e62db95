// Kinematics of physics/multibody: forward kinematics, link and COM Jacobians (finite
// differences through integrate), integrate/difference on the manifold, model validation.
#include "physics/multibody/forward_kinematics.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <string>

#include "core/error.h"
#include "physics/multibody/center_of_mass.h"
#include "physics/multibody/data.h"
#include "physics/multibody/integrate.h"
#include "physics/multibody/link_jacobian.h"
#include "physics/multibody/test_models.h"

using namespace skinbot;
using namespace skinbot::physics::multibody;
using namespace skinbot::multibody_test;

namespace {

// log of a rotation matrix as a rotation vector.
Vec3 rotationVector(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

}  // namespace

TEST(MultibodyKinematics, TwoLinkPoseByHand) {
  Model m;
  m.floating_base = false;
  m.links.resize(2);
  m.links[0].name = "base";
  m.links[0].mass_kg = 1;
  m.links[1].name = "arm";
  m.links[1].parent = 0;
  m.links[1].p_PJ = Vec3(1, 0, 0);
  m.links[1].R_PJ = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix();
  m.links[1].axis_J = Vec3::UnitZ();
  m.links[1].mass_kg = 2;
  m.links[1].p_LCom = Vec3(0.5, 0, 0);
  Data d(m);
  VecX q(1);
  q << 0.3;
  forwardKinematics(m, d, q);
  const Mat3 expected = Eigen::AngleAxisd(M_PI / 2 + 0.3, Vec3::UnitZ()).toRotationMatrix();
  EXPECT_LT((d.R_WL[1] - expected).norm(), 1e-15);
  EXPECT_LT((d.p_WL[1] - Vec3(1, 0, 0)).norm(), 1e-15);
  // COM of the arm: 0.5 m along its x axis, which points at angle pi/2 + 0.3.
  const Vec3 c(1 + 0.5 * std::cos(M_PI / 2 + 0.3), 0.5 * std::sin(M_PI / 2 + 0.3), 0);
  EXPECT_LT((d.p_WCom[1] - c).norm(), 1e-15);
  EXPECT_LT((centerOfMass(m, d, q) - (2 * c) / 3).norm(), 1e-15);
}

TEST(MultibodyKinematics, FloatingRootPoseAndVelocityConvention) {
  std::mt19937 rng(11);
  Model m = makeChain(rng, 1, true);
  Data d(m);
  VecX q = randomConfiguration(m, rng);
  q.segment<4>(3) *= 3.0;  // not normalised: forwardKinematics normalises
  VecX v = randomVector(m.nv(), rng, 1.0);
  forwardKinematics(m, d, q, v);
  const Eigen::Quaterniond quat(q(3), q(4), q(5), q(6));
  const Mat3 R = quat.normalized().toRotationMatrix();
  EXPECT_LT((d.R_WL[0] - R).norm(), 1e-14);
  // v[0..3] is the world velocity of the root origin, v[3..6] the body-frame angular velocity.
  const Vec3 w_W = d.V[0].head<3>();
  EXPECT_LT((w_W - R * v.segment<3>(3)).norm(), 1e-14);
  const Vec3 v_root = d.V[0].tail<3>() + w_W.cross(d.p_WL[0]);
  EXPECT_LT((v_root - v.head<3>()).norm(), 1e-14);
  VecX bad = q;
  bad.segment<4>(3).setZero();
  EXPECT_THROW(forwardKinematics(m, d, bad), Error);
}

TEST(MultibodyKinematics, LinkJacobianMatchesFiniteDifferencesOfIntegrate) {
  std::mt19937 rng(1);
  for (const Model& m : testModels(rng)) {
    Data d(m);
    MatX J(6, m.nv());
    VecX qp(m.nq()), qm(m.nq()), dv(m.nv());
    for (int trial = 0; trial < 5; ++trial) {
      const VecX q = randomConfiguration(m, rng);
      const int link = std::uniform_int_distribution<int>(0, m.numLinks() - 1)(rng);
      const Vec3 p_LP = randomVec(rng, -0.3, 0.3);
      forwardKinematics(m, d, q);
      linkJacobian(m, d, link, p_LP, J);
      const double eps = 1e-6;
      MatX J_fd(6, m.nv());
      for (int c = 0; c < m.nv(); ++c) {
        dv.setZero();
        dv(c) = eps;
        integrate(m, q, dv, qp);
        integrate(m, q, -dv, qm);
        forwardKinematics(m, d, qp);
        const Vec3 pp = d.p_WL[link] + d.R_WL[link] * p_LP;
        const Mat3 Rp = d.R_WL[link];
        forwardKinematics(m, d, qm);
        const Vec3 pm = d.p_WL[link] + d.R_WL[link] * p_LP;
        const Mat3 Rm = d.R_WL[link];
        J_fd.block<3, 1>(0, c) = (pp - pm) / (2 * eps);
        J_fd.block<3, 1>(3, c) = rotationVector(Rp * Rm.transpose()) / (2 * eps);
      }
      EXPECT_LT((J - J_fd).cwiseAbs().maxCoeff(), 1e-8)
          << "link " << link << " floating " << m.floating_base << "\nJ\n"
          << J << "\nJ_fd\n"
          << J_fd;
      // Columns of joints outside the link's root path are zero.
      for (int k = 1; k < m.numLinks(); ++k) {
        bool ancestor = false;
        for (int a = link; a > 0; a = m.links[a].parent) ancestor |= a == k;
        if (!ancestor) EXPECT_EQ(J.col(d.link_dof[k]).norm(), 0.0);
      }
    }
  }
}

TEST(MultibodyKinematics, ComJacobianMatchesFiniteDifferencesAndLinkJacobians) {
  std::mt19937 rng(2);
  for (const Model& m : testModels(rng)) {
    Data d(m);
    VecX qp(m.nq()), qm(m.nq()), dv(m.nv());
    for (int trial = 0; trial < 5; ++trial) {
      const VecX q = randomConfiguration(m, rng);
      const MatX Jcom = comJacobian(m, d, q);
      const Vec3 com = d.com;
      // Direct mass-weighted mean of the link COMs.
      Vec3 mc = Vec3::Zero();
      MatX J_sum = MatX::Zero(3, m.nv());
      for (int k = 0; k < m.numLinks(); ++k) {
        mc += m.links[k].mass_kg * d.p_WCom[k];
        J_sum += m.links[k].mass_kg * linkJacobian(m, d, k, m.links[k].p_LCom).topRows<3>();
      }
      EXPECT_LT((com - mc / m.totalMass()).norm(), 1e-14);
      EXPECT_LT((Jcom - J_sum / m.totalMass()).cwiseAbs().maxCoeff(), 1e-13);
      const double eps = 1e-6;
      for (int c = 0; c < m.nv(); ++c) {
        dv.setZero();
        dv(c) = eps;
        integrate(m, q, dv, qp);
        integrate(m, q, -dv, qm);
        const Vec3 cp = centerOfMass(m, d, qp);  // copies: centerOfMass returns data.com
        const Vec3 cm = centerOfMass(m, d, qm);
        const Vec3 fd = (cp - cm) / (2 * eps);
        EXPECT_LT((fd - Jcom.col(c)).norm(), 1e-8) << "column " << c;
      }
    }
  }
}

TEST(MultibodyKinematics, IntegrateAndDifferenceAreInverse) {
  std::mt19937 rng(3);
  const Model m = makeQuadruped(rng, true);
  VecX q1(m.nq()), dv2(m.nv());
  for (int trial = 0; trial < 20; ++trial) {
    const VecX q0 = randomConfiguration(m, rng);
    VecX dv = randomVector(m.nv(), rng, 1.0);  // rotation angle < pi
    integrate(m, q0, dv, q1);
    EXPECT_NEAR(q1.segment<4>(3).norm(), 1.0, 1e-15);
    difference(m, q0, q1, dv2);
    EXPECT_LT((dv2 - dv).cwiseAbs().maxCoeff(), 1e-13);
    // Body-frame convention: R1 = R0 exp([dv_rot]x).
    const Mat3 R0 = Eigen::Quaterniond(q0(3), q0(4), q0(5), q0(6)).toRotationMatrix();
    const Mat3 R1 = Eigen::Quaterniond(q1(3), q1(4), q1(5), q1(6)).toRotationMatrix();
    const Vec3 rot = dv.segment<3>(3);
    const Mat3 E = Eigen::AngleAxisd(rot.norm(), rot.normalized()).toRotationMatrix();
    EXPECT_LT((R1 - R0 * E).norm(), 1e-14);
    // In-place use (q_out aliasing q).
    VecX q_alias = q0;
    integrate(m, q_alias, dv, q_alias);
    EXPECT_LT((q_alias - q1).norm(), 1e-15);
  }
  // Tiny rotations use the series branches and stay exact (from the identity, where the
  // quaternion product adds no round-off).
  VecX q0 = randomConfiguration(m, rng);
  q0.segment<4>(3) << 1, 0, 0, 0;
  VecX dv = VecX::Zero(m.nv());
  dv(4) = 1e-12;
  integrate(m, q0, dv, q1);
  difference(m, q0, q1, dv2);
  EXPECT_NEAR(dv2(4), 1e-12, 1e-24);
  EXPECT_NEAR(dv2(3), 0.0, 1e-30);
}

TEST(MultibodyKinematics, InvalidModelsAreRejectedNamingTheLink) {
  std::mt19937 rng(4);
  const Model good = makeChain(rng, 3, true);
  auto expectError = [](const Model& m, const std::string& fragment) {
    try {
      Data d(m);
      ADD_FAILURE() << "no error for " << fragment;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  Model m = good;
  m.links[2].parent = 2;
  expectError(m, "link 2 'link2': parent index 2");
  m = good;
  m.links[1].axis_J = Vec3(1, 1, 0);
  expectError(m, "link 1 'link1': axis_J must be a unit vector");
  m = good;
  m.links[2].mass_kg = 0;
  expectError(m, "link 2 'link2': mass_kg must be > 0");
  m = good;
  m.links[0].I_Com_L = Vec3(1, 1, -1).asDiagonal();
  expectError(m, "link 0 'link0': I_Com_L must be positive definite");
  m = good;
  m.links[1].I_Com_L = Vec3(1, 1, 3).asDiagonal();
  expectError(m, "link 1 'link1': I_Com_L violates the triangle inequality");
  m = good;
  m.links[2].R_PJ(0, 0) = -m.links[2].R_PJ(0, 0);
  expectError(m, "link 2 'link2': R_PJ must be a rotation");
  m = good;
  m.links[1].lower_rad = 1;
  m.links[1].upper_rad = 0;
  expectError(m, "link 1 'link1': joint limits");
}
