#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "mesh/tet_box.h"
#include "physics/fem/backward_euler.h"
#include "physics/fem/incremental_potential.h"
#include "physics/fem/mass.h"

using namespace skinbot;
using namespace skinbot::physics::fem;

namespace {

NeoHookeanMaterial softMaterial() {
  NeoHookeanMaterial m;
  m.youngs_modulus_pa = 5.0e4;
  m.poisson_ratio = 0.3;
  m.density_kg_m3 = 1000.0;
  return m;
}

TetMesh cube(int n = 3) { return mesh::makeTetBox(Vec3(0, 0, 0), Vec3(0.04, 0.04, 0.04), n, n, n); }

/// v_i = v0 + w x (x_i - c): a rigid spin about c plus a translation.
VecX spinningVelocity(const VecX& x, const Vec3& v0, const Vec3& w, const Vec3& c) {
  VecX v(x.size());
  for (int i = 0; i < x.size() / 3; ++i)
    v.segment<3>(3 * i) = v0 + w.cross(x.segment<3>(3 * i) - c);
  return v;
}

}  // namespace

TEST(BackwardEuler, FreeSpinningBoxConservesMomentumAndDissipatesEnergy) {
  for (double beta : {0.0, 2e-3}) {
    FemModelOptions o;
    o.gravity_W = Vec3::Zero();
    o.rayleigh_beta_s = beta;
    const FemModel model = makeFemModel(cube(), {softMaterial()}, {}, o);
    FemData data(model);
    data.v = spinningVelocity(data.x, Vec3(0.5, 0.1, -0.2), Vec3(3.0, 1.0, 20.0),
                              Vec3(0.02, 0.02, 0.02));
    const Vec3 p0 = linearMomentum(model, data.v);
    const Vec3 L0 = angularMomentum(model, data.x, data.v);
    double energy = kineticEnergy(model, data.v) + model.elastic.value(data.x);
    double max_p_err = 0.0, max_L_err = 0.0;
    for (int s = 0; s < 50; ++s) {
      const StepStats st = step(model, data, 2e-3);
      ASSERT_TRUE(st.converged) << "step " << s;
      const double e = kineticEnergy(model, data.v) + model.elastic.value(data.x);
      EXPECT_LE(e, energy * (1.0 + 1e-12)) << "energy grew at step " << s << " beta " << beta;
      energy = e;
      max_p_err = std::max(max_p_err, (linearMomentum(model, data.v) - p0).norm() / p0.norm());
      max_L_err =
          std::max(max_L_err, (angularMomentum(model, data.x, data.v) - L0).norm() / L0.norm());
    }
    EXPECT_LT(max_p_err, 1e-9) << "beta " << beta;
    // Backward Euler damps the spin a little; Rayleigh stiffness damping with the prestressed
    // K(x_n) also resists rigid rotation, so angular momentum is only checked without it.
    if (beta == 0.0) EXPECT_LT(max_L_err, 0.05);
    std::printf("spinning box, beta %.0e s: max relative drift of p %.2e, of L %.2e\n", beta,
                max_p_err, max_L_err);
    EXPECT_EQ(data.step_index, 50);
    EXPECT_EQ(data.factor.analyzeCount(), 1) << "symbolic analysis was not reused";
  }
}

TEST(BackwardEuler, FreeFallAndMassDampingAreExact) {
  FemModelOptions o;
  o.gravity_W = Vec3(0.0, 0.0, -9.81);
  const FemModel falling = makeFemModel(cube(2), {softMaterial()}, {}, o);
  FemData d(falling);
  const double dt = 1e-3;
  for (int s = 0; s < 10; ++s) step(falling, d, dt);
  // Rigid translation: no deformation, v = n dt g exactly (up to round-off) at every vertex.
  for (int i = 0; i < falling.numVertices(); ++i) {
    EXPECT_NEAR(d.v(3 * i + 2), -9.81 * 10 * dt, 1e-10);
    EXPECT_NEAR(d.v(3 * i), 0.0, 1e-10);
  }
  // Mass damping alone: v_{n+1} = v_n / (1 + alpha dt) for a translating body.
  o.gravity_W = Vec3::Zero();
  o.rayleigh_alpha_per_s = 5.0;
  const FemModel damped = makeFemModel(cube(2), {softMaterial()}, {}, o);
  FemData e(damped);
  for (int i = 0; i < damped.numVertices(); ++i) e.v.segment<3>(3 * i) = Vec3(1.0, -0.5, 0.25);
  const Vec3 p0 = linearMomentum(damped, e.v);
  for (int s = 0; s < 10; ++s) step(damped, e, dt);
  const Vec3 expected = p0 / std::pow(1.0 + 5.0 * dt, 10);
  EXPECT_LT((linearMomentum(damped, e.v) - expected).norm(), 1e-10 * p0.norm());
}

TEST(BackwardEuler, FixedVerticesStayAndDampingRemovesEnergy) {
  const TetMesh bar = mesh::makeTetBox(Vec3(0, 0, 0), Vec3(0.1, 0.02, 0.02), 5, 1, 1);
  std::vector<int> fixed;
  for (int v = 0; v < bar.numVertices(); ++v) {
    if (bar.V(v, 0) < 1e-12) fixed.push_back(v);
  }
  double final_energy[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    FemModelOptions o;
    o.fixed_vertices = fixed;
    o.gravity_W = Vec3::Zero();
    o.rayleigh_beta_s = k == 0 ? 0.0 : 0.01;
    const FemModel model = makeFemModel(bar, {softMaterial()}, {}, o);
    FemData data(model);
    // Start stretched by 10% along x (fixed end held at x = 0).
    for (int v = 0; v < model.numVertices(); ++v) data.x(3 * v) *= 1.1;
    const VecX x0 = data.x;
    double energy = model.elastic.value(data.x);
    for (int s = 0; s < 40; ++s) {
      const StepStats st = step(model, data, 2e-3);
      ASSERT_TRUE(st.converged);
      EXPECT_GE(st.iterations, 1);
      EXPECT_GE(st.assembly_s, 0.0);
      EXPECT_GE(st.factorization_s, 0.0);
      const double e = kineticEnergy(model, data.v) + model.elastic.value(data.x);
      EXPECT_LE(e, energy * (1 + 1e-12));
      energy = e;
    }
    for (int v : fixed) {
      EXPECT_EQ(data.x.segment<3>(3 * v), x0.segment<3>(3 * v));
      EXPECT_EQ(data.v.segment<3>(3 * v), Vec3::Zero());
    }
    final_energy[k] = energy;
  }
  EXPECT_LT(final_energy[1], 0.9 * final_energy[0]) << "stiffness damping had no visible effect";
}

TEST(BackwardEuler, NanGuardKeepsThePreviousState) {
  const FemModel model = makeFemModel(cube(2), {softMaterial()}, {}, {});
  FemData data(model);
  for (int s = 0; s < 3; ++s) step(model, data, 1e-3);
  const VecX x = data.x;
  data.v(5) = std::nan("");
  try {
    step(model, data, 1e-3);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNumerical);
    EXPECT_NE(std::string(e.what()).find("FEM step 3"), std::string::npos) << e.what();
  }
  EXPECT_EQ(data.x, x);
  EXPECT_EQ(data.step_index, 3);
  data.v.setZero();
  VecX f = VecX::Zero(model.numDofs());
  f(7) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(step(model, data, 1e-3, f), Error);
  EXPECT_THROW(step(model, data, 0.0), Error);
  EXPECT_THROW(step(model, data, 1e-3, VecX::Zero(5)), Error);
}

TEST(BackwardEuler, LinearizedSystemIsOneNewtonStepOfTheIncrementalPotential) {
  const TetMesh bar = mesh::makeTetBox(Vec3(0, 0, 0), Vec3(0.06, 0.02, 0.02), 3, 1, 1);
  std::vector<int> fixed;
  for (int v = 0; v < bar.numVertices(); ++v) {
    if (bar.V(v, 0) < 1e-12) fixed.push_back(v);
  }
  FemModelOptions o;
  o.fixed_vertices = fixed;
  o.rayleigh_alpha_per_s = 0.5;
  o.rayleigh_beta_s = 0.002;
  o.mass_type = MassType::kConsistent;
  const FemModel model = makeFemModel(bar, {softMaterial()}, {}, o);
  FemData data(model);
  for (int s = 0; s < 5; ++s) step(model, data, 2e-3);  // a deformed, moving state
  const double dt = 2e-3;
  VecX f_ext = VecX::Zero(model.numDofs());
  f_ext(3 * (model.numVertices() - 1) + 1) = 0.01;
  const LinearizedSystem lin = linearize(model, data, dt, f_ext);

  // Independent construction: A = M/dt^2 + (alpha M + beta K)/dt + K, b = M v/dt - grad + f.
  const int N = model.numDofs();
  auto ws = model.elastic.makeWorkspace();
  VecX grad;
  Eigen::SparseMatrix<double> K = model.elastic.hessianPattern().pattern();
  model.elastic.evaluate(data.x, grad, &K, model.projection, ws);
  VecX rho(model.numTets());
  rho.setConstant(softMaterial().density_kg_m3);
  const Eigen::MatrixXd M = consistentMassMatrix(model.rest, rho);
  const Eigen::MatrixXd Kf = Eigen::MatrixXd(K).selfadjointView<Eigen::Lower>();
  Eigen::MatrixXd A = M / (dt * dt) + (0.5 * M + 0.002 * Kf) / dt + Kf;
  VecX b = M * data.v / dt - grad + model.gravity_force_W + f_ext;
  for (int i = 0; i < N; ++i) {
    if (!model.dof_fixed[i]) continue;
    A.row(i).setZero();
    A.col(i).setZero();
    A(i, i) = 1.0;
    b(i) = 0.0;
  }
  const Eigen::MatrixXd A_lin = Eigen::MatrixXd(lin.A_lower).selfadjointView<Eigen::Lower>();
  EXPECT_LT((A_lin - A).norm(), 1e-10 * A.norm());
  EXPECT_LT((lin.b - b).norm(), 1e-10 * b.norm());

  // Many right-hand sides with the same factor.
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(N, 6);
  const Eigen::MatrixXd X = solveLinearized(data, B);
  EXPECT_LT((A * X - B).norm(), 1e-9 * B.norm());

  // The linearized step approximates the full nonlinear step to second order.
  const VecX dx_lin = solveLinearized(data, lin.b);
  FemData full(model);
  full.x = data.x;
  full.v = data.v;
  step(model, full, dt, f_ext);
  const VecX dx_full = full.x - data.x;
  EXPECT_LT((dx_lin - dx_full).norm(), 1e-2 * dx_full.norm());
  // applyStep commits it.
  const VecX x_before = data.x;
  applyStep(model, data, dt, dx_lin);
  EXPECT_LT((data.x - x_before - dx_lin).norm(), 1e-15);
  EXPECT_LT((data.v - dx_lin / dt).norm(), 1e-12 * data.v.norm());
}
