// Dynamics of physics/multibody: mass matrix (CRBA), bias forces and inverse dynamics (RNEA),
// forward dynamics with the tree L^T D L solve, external wrenches, energy and momentum balance.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

#include "core/error.h"
#include "physics/multibody/bias_forces.h"
#include "physics/multibody/center_of_mass.h"
#include "physics/multibody/data.h"
#include "physics/multibody/energy.h"
#include "physics/multibody/external_forces.h"
#include "physics/multibody/forward_dynamics.h"
#include "physics/multibody/forward_kinematics.h"
#include "physics/multibody/integrate.h"
#include "physics/multibody/inverse_dynamics.h"
#include "physics/multibody/link_jacobian.h"
#include "physics/multibody/mass_matrix.h"
#include "physics/multibody/momentum.h"
#include "physics/multibody/test_models.h"
#include "physics/multibody/tree_ldlt.h"

using namespace skinbot;
using namespace skinbot::physics::multibody;
using namespace skinbot::multibody_test;

namespace {

std::vector<LinkWrench> randomWrenches(const Model& m, std::mt19937& rng) {
  std::vector<LinkWrench> w(m.numLinks());
  for (auto& x : w) {
    x.force_W = randomVec(rng, -5, 5);
    x.torque_W = randomVec(rng, -1, 1);
    x.p_LP = randomVec(rng, -0.2, 0.2);
  }
  return w;
}

}  // namespace

TEST(MultibodyDynamics, MassMatrixIsSymmetricPositiveDefiniteAndGivesKineticEnergy) {
  std::mt19937 rng(10);
  for (const Model& m : testModels(rng)) {
    Data d(m);
    for (int trial = 0; trial < 10; ++trial) {
      const VecX q = randomConfiguration(m, rng);
      const VecX v = randomVector(m.nv(), rng, 2.0);
      const MatX M = massMatrix(m, d, q);
      EXPECT_EQ((M - M.transpose()).cwiseAbs().maxCoeff(), 0.0);
      const Eigen::SelfAdjointEigenSolver<MatX> eig(M);
      EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
      // Kinetic energy straight from the link spatial velocities (test-side formula).
      forwardKinematics(m, d, q, v);
      double ke = 0;
      for (int k = 0; k < m.numLinks(); ++k) {
        const Vec3 w = d.V[k].head<3>();
        const Vec3 vc = d.V[k].tail<3>() + w.cross(d.p_WCom[k]);
        const Mat3 I_W = d.R_WL[k] * m.links[k].I_Com_L * d.R_WL[k].transpose();
        ke += 0.5 * m.links[k].mass_kg * vc.squaredNorm() + 0.5 * w.dot(I_W * w);
      }
      const double quad = 0.5 * v.dot(M * v);
      EXPECT_NEAR(quad, ke, 1e-12 * ke);
      EXPECT_NEAR(kineticEnergy(m, d, q, v), ke, 1e-12 * ke);
      // M = sum_k J_k^T diag(m_k 1, I_k) J_k (DESIGN.md's definition) with Jacobians at the COMs.
      MatX M_sum = MatX::Zero(m.nv(), m.nv());
      forwardKinematics(m, d, q);
      for (int k = 0; k < m.numLinks(); ++k) {
        const MatX J = linkJacobian(m, d, k, m.links[k].p_LCom);
        const Mat3 I_W = d.R_WL[k] * m.links[k].I_Com_L * d.R_WL[k].transpose();
        M_sum += m.links[k].mass_kg * J.topRows<3>().transpose() * J.topRows<3>() +
                 J.bottomRows<3>().transpose() * I_W * J.bottomRows<3>();
      }
      EXPECT_LT(relErr(M, M_sum), 1e-13);
    }
  }
}

TEST(MultibodyDynamics, RneaColumnsEqualCrbaMassMatrix) {
  std::mt19937 rng(11);
  for (const Model& m : testModels(rng)) {
    Data d(m);
    const VecX q = randomConfiguration(m, rng);
    const VecX v = randomVector(m.nv(), rng, 2.0);
    const MatX M = massMatrix(m, d, q);
    const VecX h = biasForces(m, d, q, v);
    const VecX zero = VecX::Zero(m.nv());
    EXPECT_LT(relErr(inverseDynamics(m, d, q, v, zero), h), 1e-15);
    for (int c = 0; c < m.nv(); ++c) {
      const VecX e = VecX::Unit(m.nv(), c);
      const VecX col = inverseDynamics(m, d, q, v, e) - h;
      EXPECT_LT((col - M.col(c)).norm(), 1e-12 * M.norm()) << "column " << c;
    }
  }
}

TEST(MultibodyDynamics, GravityBiasIsMinusJacobianTransposeWeight) {
  std::mt19937 rng(12);
  for (const Model& m : testModels(rng)) {
    Data d(m);
    const VecX q = randomConfiguration(m, rng);
    const VecX h = biasForces(m, d, q, VecX::Zero(m.nv()));
    VecX g = VecX::Zero(m.nv());
    for (int k = 0; k < m.numLinks(); ++k) {
      const MatX J = linkJacobian(m, d, k, m.links[k].p_LCom);
      g -= J.topRows<3>().transpose() * (m.links[k].mass_kg * m.gravity_W);
    }
    EXPECT_LT(relErr(h, g), 1e-13);
  }
}

TEST(MultibodyDynamics, ExternalWrenchesMapThroughLinkJacobians) {
  std::mt19937 rng(13);
  for (const Model& m : testModels(rng)) {
    Data d(m);
    const VecX q = randomConfiguration(m, rng);
    const auto w = randomWrenches(m, rng);
    forwardKinematics(m, d, q);
    VecX tau(m.nv());
    computeGeneralizedExternalForces(m, d, w, tau);
    VecX ref = VecX::Zero(m.nv());
    for (int k = 0; k < m.numLinks(); ++k) {
      const MatX J = linkJacobian(m, d, k, w[k].p_LP);
      ref +=
          J.topRows<3>().transpose() * w[k].force_W + J.bottomRows<3>().transpose() * w[k].torque_W;
    }
    EXPECT_LT(relErr(tau, ref), 1e-14);
    // Inverse dynamics subtracts them: tau = M a + h - J^T w.
    const VecX v = randomVector(m.nv(), rng, 1.0);
    const VecX a = randomVector(m.nv(), rng, 1.0);
    const VecX with = inverseDynamics(m, d, q, v, a, w);
    const VecX without = inverseDynamics(m, d, q, v, a);
    EXPECT_LT(relErr(without - with, ref), 1e-12);
  }
}

TEST(MultibodyDynamics, InverseDynamicsInvertsForwardDynamics) {
  std::mt19937 rng(14);
  for (const Model& m : testModels(rng)) {
    Data d(m);
    for (int trial = 0; trial < 10; ++trial) {
      const VecX q = randomConfiguration(m, rng);
      const VecX v = randomVector(m.nv(), rng, 2.0);
      const VecX tau = randomVector(m.nv(), rng, 3.0);
      const auto w = randomWrenches(m, rng);
      const VecX a = forwardDynamics(m, d, q, v, tau);
      EXPECT_LT(relErr(inverseDynamics(m, d, q, v, a), tau), 1e-10);
      const VecX aw = forwardDynamics(m, d, q, v, tau, w);
      EXPECT_LT(relErr(inverseDynamics(m, d, q, v, aw, w), tau), 1e-10);
    }
  }
}

TEST(MultibodyDynamics, TreeLdltReconstructsAndSolvesLikeDenseLdlt) {
  std::mt19937 rng(15);
  for (const Model& m : testModels(rng)) {
    Data d(m);
    const MatX M = massMatrix(m, d, randomConfiguration(m, rng));
    MatX LD = M;
    factorTreeLdlt(d.dof_parent, LD);
    MatX L = MatX::Identity(m.nv(), m.nv());
    for (int k = 0; k < m.nv(); ++k) {
      for (int i = d.dof_parent[k]; i >= 0; i = d.dof_parent[i]) L(k, i) = LD(k, i);
    }
    const MatX D = LD.diagonal().asDiagonal();
    EXPECT_LT(relErr(L.transpose() * D * L, M), 1e-14);
    const VecX b = randomVector(m.nv(), rng, 1.0);
    VecX x = b;
    solveTreeLdlt(d.dof_parent, LD, x);
    EXPECT_LT(relErr(x, M.ldlt().solve(b)), 1e-11);
  }
}

TEST(MultibodyDynamics, FreeFallAcceleratesEveryLinkWithGravity) {
  std::mt19937 rng(16);
  Model m = makeQuadruped(rng, true);
  m.gravity_W = Vec3(0.3, -1.0, -9.0);
  Data d(m);
  const VecX q = randomConfiguration(m, rng);
  const VecX a = forwardDynamics(m, d, q, VecX::Zero(m.nv()), VecX::Zero(m.nv()));
  VecX expected = VecX::Zero(m.nv());
  expected.head<3>() = m.gravity_W;
  EXPECT_LT((a - expected).cwiseAbs().maxCoeff(), 1e-12);
}

// Along the continuous dynamics a = forwardDynamics(q, v, tau, w): d(K + U)/dt equals the power
// of the applied forces, d P/dt = m g + sum f, and d L_O/dt = sum (c_k x m_k g) + sum (p x f + t)
// (joint torques are internal; root generalized forces are left at zero). Central differences
// along q(t +- e) = q (+) (+-e v), v(t +- e) = v +- e a.
TEST(MultibodyDynamics, EnergyAndMomentumBalanceAlongForwardDynamics) {
  std::mt19937 rng(17);
  for (const Model& m : testModels(rng)) {
    Data d(m);
    for (int trial = 0; trial < 3; ++trial) {
      const VecX q = randomConfiguration(m, rng);
      const VecX v = randomVector(m.nv(), rng, 1.5);
      VecX tau = randomVector(m.nv(), rng, 2.0);
      if (m.floating_base) tau.head<6>().setZero();
      const auto w = randomWrenches(m, rng);
      const VecX a = forwardDynamics(m, d, q, v, tau, w);
      const double power = v.dot(tau + d.tau_ext);
      // Applied external force and moment about the origin, plus gravity.
      forwardKinematics(m, d, q);
      Vec3 force = m.totalMass() * m.gravity_W;
      Vec3 moment = Vec3::Zero();
      for (int k = 0; k < m.numLinks(); ++k) {
        const Vec3 p = d.p_WL[k] + d.R_WL[k] * w[k].p_LP;
        force += w[k].force_W;
        moment += p.cross(w[k].force_W) + w[k].torque_W +
                  d.p_WCom[k].cross(m.links[k].mass_kg * m.gravity_W);
      }
      const double e = 1e-5;
      VecX qp(m.nq()), qm(m.nq());
      integrate(m, q, e * v, qp);
      integrate(m, q, -e * v, qm);
      const VecX vp = v + e * a, vm = v - e * a;
      const double Ep = kineticEnergy(m, d, qp, vp) + potentialEnergy(m, d, qp);
      const double Em = kineticEnergy(m, d, qm, vm) + potentialEnergy(m, d, qm);
      EXPECT_NEAR((Ep - Em) / (2 * e), power, 1e-7 * (1 + std::abs(power)));
      if (!m.floating_base) continue;  // the base reaction is not an applied force
      const Momentum hp = momentum(m, d, qp, vp);
      const Momentum hm = momentum(m, d, qm, vm);
      EXPECT_LT(((hp.linear_W - hm.linear_W) / (2 * e) - force).norm(), 1e-7 * force.norm());
      EXPECT_LT(((hp.angular_W - hm.angular_W) / (2 * e) - moment).norm(), 1e-7 * moment.norm());
    }
  }
}

TEST(MultibodyDynamics, LinearMomentumIsTotalMassTimesComVelocity) {
  std::mt19937 rng(18);
  for (const Model& m : testModels(rng)) {
    Data d(m);
    const VecX q = randomConfiguration(m, rng);
    const VecX v = randomVector(m.nv(), rng, 2.0);
    const VecX com_dot = comJacobian(m, d, q) * v;
    const Momentum h = momentum(m, d, q, v);
    EXPECT_LT((h.linear_W - m.totalMass() * com_dot).norm(), 1e-13 * h.linear_W.norm());
    // Generalized momentum M v: its root rows are the world linear momentum and the angular
    // momentum about the root origin in root axes.
    if (m.floating_base) {
      const VecX Mv = massMatrix(m, d, q) * v;
      EXPECT_LT((Mv.head<3>() - h.linear_W).norm(), 1e-13 * h.linear_W.norm());
      const Vec3 p_WR = q.head<3>();
      const Vec3 L_R = h.angular_W - p_WR.cross(h.linear_W);
      EXPECT_LT((d.R_WL[0] * Mv.segment<3>(3) - L_R).norm(), 1e-12 * L_R.norm());
    }
  }
}

TEST(MultibodyDynamics, SizeMismatchesAreRejected) {
  std::mt19937 rng(19);
  const Model m = makeChain(rng, 3, true);
  const Model other = makeChain(rng, 4, true);
  Data d(m);
  const VecX q = randomConfiguration(m, rng);
  EXPECT_THROW(massMatrix(m, d, VecX::Zero(m.nq() - 1)), Error);
  EXPECT_THROW(biasForces(other, d, randomConfiguration(other, rng), VecX::Zero(other.nv())),
               Error);
  EXPECT_THROW(
      inverseDynamics(m, d, q, VecX::Zero(m.nv()), VecX::Zero(m.nv()), std::vector<LinkWrench>(2)),
      Error);
}
