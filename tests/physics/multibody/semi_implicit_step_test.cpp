// semiImplicitStep: the DESIGN.md scheme (M, h at the start of the step, damping implicit),
// exact free fall, unconditional stability of implicit damping, and conservation of momentum
// and energy of a free-floating robot (first-order drift of the semi-implicit scheme, and an
// RK4 reference that shows the continuous dynamics conserve them to round-off).
#include "physics/multibody/semi_implicit_step.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "core/error.h"
#include "physics/multibody/bias_forces.h"
#include "physics/multibody/data.h"
#include "physics/multibody/energy.h"
#include "physics/multibody/forward_dynamics.h"
#include "physics/multibody/integrate.h"
#include "physics/multibody/mass_matrix.h"
#include "physics/multibody/momentum.h"
#include "physics/multibody/test_models.h"

using namespace skinbot;
using namespace skinbot::physics::multibody;
using namespace skinbot::multibody_test;

namespace {

struct Invariants {
  Vec3 P, L;
  double E;
};

Invariants invariants(const Model& m, Data& d, const VecX& q, const VecX& v) {
  const Momentum h = momentum(m, d, q, v);
  return {h.linear_W, h.angular_W, kineticEnergy(m, d, q, v) + potentialEnergy(m, d, q)};
}

struct Drift {
  double P, L, E;  // max over the run of |X(t) - X(0)| / |X(0)|
};

// Free-floating quadruped in zero gravity with random initial velocities, no torques.
struct FreeFloatingCase {
  Model model;
  VecX q0, v0;
};

FreeFloatingCase freeFloating(unsigned seed) {
  std::mt19937 rng(seed);
  FreeFloatingCase c{makeQuadruped(rng, true), VecX(), VecX()};
  c.model.gravity_W.setZero();
  c.q0 = randomConfiguration(c.model, rng);
  c.v0 = randomVector(c.model.nv(), rng, 1.0);
  return c;
}

Drift runSemiImplicit(const FreeFloatingCase& c, double dt, double T) {
  const Model& m = c.model;
  Data d(m);
  VecX q = c.q0, v = c.v0;
  const VecX tau = VecX::Zero(m.nv());
  const Invariants I0 = invariants(m, d, q, v);
  Drift drift{0, 0, 0};
  const int steps = static_cast<int>(std::lround(T / dt));
  for (int s = 0; s < steps; ++s) {
    semiImplicitStep(m, d, q, v, tau, dt, {}, q, v);
    const Invariants I = invariants(m, d, q, v);
    drift.P = std::max(drift.P, (I.P - I0.P).norm() / I0.P.norm());
    drift.L = std::max(drift.L, (I.L - I0.L).norm() / I0.L.norm());
    drift.E = std::max(drift.E, std::abs(I.E - I0.E) / std::abs(I0.E));
  }
  return drift;
}

// Classical RK4 of (q, v) with the quaternion integrated in R^4 (dq/dt = 0.5 q (0, w)) and
// renormalised after each step, accelerations from forwardDynamics.
void qdot(const Model& m, const VecX& q, const VecX& v, VecX& out) {
  out.resize(m.nq());
  out.head<3>() = v.head<3>();
  const Eigen::Quaterniond quat(q(3), q(4), q(5), q(6));
  const Eigen::Quaterniond w(0, v(3), v(4), v(5));
  const Eigen::Quaterniond dq = quat * w;
  out(3) = 0.5 * dq.w();
  out(4) = 0.5 * dq.x();
  out(5) = 0.5 * dq.y();
  out(6) = 0.5 * dq.z();
  out.tail(m.numJoints()) = v.tail(m.numJoints());
}

Drift runRk4(const FreeFloatingCase& c, double dt, double T) {
  const Model& m = c.model;
  Data d(m);
  VecX q = c.q0, v = c.v0;
  const VecX tau = VecX::Zero(m.nv());
  const Invariants I0 = invariants(m, d, q, v);
  Drift drift{0, 0, 0};
  VecX kq[4], kv[4];
  const int steps = static_cast<int>(std::lround(T / dt));
  for (int s = 0; s < steps; ++s) {
    const double c_stage[4] = {0, 0.5, 0.5, 1};
    for (int i = 0; i < 4; ++i) {
      VecX qi = q, vi = v;
      if (i > 0) {
        qi += c_stage[i] * dt * kq[i - 1];
        vi += c_stage[i] * dt * kv[i - 1];
      }
      qdot(m, qi, vi, kq[i]);
      kv[i] = forwardDynamics(m, d, qi, vi, tau);
    }
    q += dt / 6 * (kq[0] + 2 * kq[1] + 2 * kq[2] + kq[3]);
    v += dt / 6 * (kv[0] + 2 * kv[1] + 2 * kv[2] + kv[3]);
    q.segment<4>(3).normalize();
    const Invariants I = invariants(m, d, q, v);
    drift.P = std::max(drift.P, (I.P - I0.P).norm() / I0.P.norm());
    drift.L = std::max(drift.L, (I.L - I0.L).norm() / I0.L.norm());
    drift.E = std::max(drift.E, std::abs(I.E - I0.E) / std::abs(I0.E));
  }
  return drift;
}

}  // namespace

TEST(MultibodyStep, WithoutDampingItIsForwardDynamicsThenIntegrate) {
  std::mt19937 rng(300);
  for (bool floating : {true, false}) {
    const Model m = makeQuadruped(rng, floating);
    Data d(m);
    const VecX q = randomConfiguration(m, rng);
    const VecX v = randomVector(m.nv(), rng, 2.0);
    const VecX tau = randomVector(m.nv(), rng, 2.0);
    std::vector<LinkWrench> w(m.numLinks());
    w[5].force_W = Vec3(1, -2, 3);
    w[5].p_LP = Vec3(0.1, 0, 0);
    const double dt = 5e-3;
    VecX qn(m.nq()), vn(m.nv()), q_ref(m.nq());
    semiImplicitStep(m, d, q, v, tau, dt, w, qn, vn);
    const VecX a = forwardDynamics(m, d, q, v, tau, w);
    const VecX v_ref = v + dt * a;
    integrate(m, q, dt * v_ref, q_ref);
    EXPECT_LT((vn - v_ref).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((qn - q_ref).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(MultibodyStep, FreeFallIsExact) {
  std::mt19937 rng(301);
  const Model m = makeQuadruped(rng, true);
  Data d(m);
  const VecX q = randomConfiguration(m, rng);
  const VecX zero = VecX::Zero(m.nv());
  VecX qn(m.nq()), vn(m.nv());
  const double dt = 1e-2;
  semiImplicitStep(m, d, q, zero, zero, dt, {}, qn, vn);
  VecX v_expected = zero;
  v_expected.head<3>() = dt * m.gravity_W;
  EXPECT_LT((vn - v_expected).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((qn.head<3>() - (q.head<3>() + dt * dt * m.gravity_W)).norm(), 1e-15);
  EXPECT_LT((qn.tail(m.nq() - 3) - q.tail(m.nq() - 3)).cwiseAbs().maxCoeff(), 1e-15);
}

// (M + dt D)(v+ - v) = dt (tau - h - D v) holds, and with damping far beyond the explicit
// stability limit (dt d / M_jj >> 2) the motion decays monotonically in energy instead of
// blowing up.
TEST(MultibodyStep, ImplicitDampingIsExactAndUnconditionallyStable) {
  std::mt19937 rng(302);
  Model m = makeQuadruped(rng, false);
  m.gravity_W.setZero();
  for (int k = 1; k < m.numLinks(); ++k) m.links[k].damping_nms = 50.0;
  Data d(m);
  VecX q = randomConfiguration(m, rng);
  VecX v = randomVector(m.nv(), rng, 3.0);
  const VecX tau = VecX::Zero(m.nv());
  const double dt = 0.05;
  const MatX M = massMatrix(m, d, q);
  EXPECT_GT(dt * 50.0 / M.diagonal().maxCoeff(), 10.0);  // explicit Euler would diverge
  const VecX h = biasForces(m, d, q, v);
  VecX qn(m.nq()), vn(m.nv());
  semiImplicitStep(m, d, q, v, tau, dt, {}, qn, vn);
  const VecX D = VecX::Constant(m.nv(), 50.0);
  const VecX residual =
      (M + dt * MatX(D.asDiagonal())) * (vn - v) - dt * (tau - h - D.cwiseProduct(v));
  EXPECT_LT(residual.norm(), 1e-12 * (dt * h.norm() + M.norm() * v.norm()));
  double E = kineticEnergy(m, d, q, v);
  const double E0 = E;
  for (int s = 0; s < 100; ++s) {
    semiImplicitStep(m, d, q, v, tau, dt, {}, q, v);
    const double En = kineticEnergy(m, d, q, v);
    EXPECT_LE(En, E * (1 + 1e-12)) << "step " << s;
    E = En;
  }
  EXPECT_LT(E, 1e-6 * E0);
}

// Free-floating quadruped, zero gravity, no torques, random initial velocities, 1 s.
// The semi-implicit scheme evaluates M and h at the start of the step, so in these (MuJoCo)
// coordinates it conserves none of P, L, E exactly: per step each changes by O(dt^2) (e.g.
// P(q+, v+) - P(q, v) = [(M(q+) - M(q)) v+ - dt h(q, v)]_lin), i.e. O(dt) over a fixed time.
// We assert (a) the drift at dt = 1 ms stays below 1e-3 (relative) for P, L and E, and (b) it
// is first order: halving dt halves it (ratio in [1.8, 2.2]). Measured values are printed.
TEST(MultibodyStep, FreeFloatingDriftIsFirstOrderInDt) {
  const FreeFloatingCase c = freeFloating(303);
  const Drift d1 = runSemiImplicit(c, 1e-3, 1.0);
  const Drift d2 = runSemiImplicit(c, 5e-4, 1.0);
  std::printf(
      "[step] semi-implicit, 1 s: dt=1ms drift P %.2e L %.2e E %.2e; dt=0.5ms P %.2e L "
      "%.2e E %.2e\n",
      d1.P, d1.L, d1.E, d2.P, d2.L, d2.E);
  EXPECT_LT(d1.P, 1e-3);
  EXPECT_LT(d1.L, 1e-3);
  EXPECT_LT(d1.E, 1e-3);
  for (const auto& [a, b] : {std::pair{d1.P, d2.P}, {d1.L, d2.L}, {d1.E, d2.E}}) {
    EXPECT_GT(a / b, 1.8);
    EXPECT_LT(a / b, 2.2);
  }
}

// The continuous dynamics (forwardDynamics) conserve P, L and E: with RK4 at dt = 1 ms over
// 1 s the drift is at the level of RK4's O(dt^4) error and round-off.
TEST(MultibodyStep, ForwardDynamicsConservesMomentumAndEnergyUnderRk4) {
  const FreeFloatingCase c = freeFloating(303);
  const Drift d = runRk4(c, 1e-3, 1.0);
  std::printf("[step] RK4 reference, 1 s at dt=1ms: drift P %.2e L %.2e E %.2e\n", d.P, d.L, d.E);
  EXPECT_LT(d.P, 1e-10);
  EXPECT_LT(d.L, 1e-10);
  EXPECT_LT(d.E, 1e-10);
}

TEST(MultibodyStep, RejectsBadTimeStep) {
  std::mt19937 rng(304);
  const Model m = makeChain(rng, 3, true);
  Data d(m);
  const VecX q = randomConfiguration(m, rng);
  VecX qn(m.nq()), vn(m.nv());
  const VecX z = VecX::Zero(m.nv());
  EXPECT_THROW(semiImplicitStep(m, d, q, z, z, 0.0, {}, qn, vn), Error);
  EXPECT_THROW(semiImplicitStep(m, d, q, z, z, -1e-3, {}, qn, vn), Error);
}
