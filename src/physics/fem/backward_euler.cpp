#include "physics/fem/backward_euler.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/timer.h"
#include "physics/fem/incremental_potential.h"

namespace skinbot::physics::fem {
namespace {

void checkStepArguments(const FemModel& model, double dt, const Eigen::Ref<const VecX>& f_ext,
                        const char* who) {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throwBadInput(std::string(who) + ": dt = " + std::to_string(dt) + " s, expected > 0");
  }
  if (f_ext.size() != 0 && f_ext.size() != model.numDofs()) {
    throwBadInput(std::string(who) + ": f_ext has " + std::to_string(f_ext.size()) +
                  " entries, expected 3 #V = " + std::to_string(model.numDofs()) + " or none");
  }
  if (f_ext.size() != 0 && !f_ext.allFinite()) {
    throwBadInput(std::string(who) + ": f_ext is not finite");
  }
}

/// Fills data.terms for a backward-Euler step from (data.x, data.v).
void setStepTerms(const FemModel& model, FemData& data, double dt,
                  const Eigen::Ref<const VecX>& f_ext) {
  IncrementalPotentialTerms& t = data.terms;
  t.inertia_weight = 1.0 / (dt * dt);
  t.mass_damping_weight = model.rayleigh_alpha_per_s / dt;
  t.stiffness_damping_weight = model.rayleigh_beta_s / dt;
  t.x_ref = data.x;
  t.x_hat = data.x + dt * data.v;
  for (int i = 0; i < model.numDofs(); ++i) {
    if (model.dof_fixed[i]) t.x_hat[i] = data.x[i];
  }
  t.force = model.gravity_force_W;
  if (f_ext.size() != 0) t.force += f_ext;
}

}  // namespace

StepStats step(const FemModel& model, FemData& data, double dt, const Eigen::Ref<const VecX>& f_ext,
               const NewtonOptions& options) {
  checkStepArguments(model, dt, f_ext, "fem::step");
  const std::string what = "FEM step " + std::to_string(data.step_index);
  if (!data.x.allFinite() || !data.v.allFinite()) {
    throwNumerical(what + ": the state (x or v) is not finite before the step");
  }
  setStepTerms(model, data, dt, f_ext);
  IncrementalPotentialTerms& t = data.terms;
  double assembly_s = 0.0;
  if (t.stiffness_damping_weight > 0.0) {
    // K_n for the stiffness-proportional damping, assembled into the system matrix's values.
    const double t0 = nowSeconds();
    model.elastic.evaluate(data.x, data.gradient, &data.system_matrix, model.projection,
                           data.elastic_ws);
    std::copy(data.system_matrix.valuePtr(),
              data.system_matrix.valuePtr() + data.system_matrix.nonZeros(),
              t.stiffness_ref.begin());
    assembly_s = nowSeconds() - t0;
  }
  // Start at x_hat (keeps linear momentum exact along the Newton path); fall back to x_n if
  // x_hat inverts a tet.
  VecX& x = data.x_iterate;
  x = t.x_hat;
  if (!std::isfinite(incrementalPotentialValue(model, data, x))) x = data.x;
  StepStats st = minimizeIncrementalPotential(model, data, x, options, what);
  st.assembly_s += assembly_s;
  st.total_s += assembly_s;
  // v_{n+1} = (x - x_n) / dt, staged in data.dx before committing.
  data.dx = (x - data.x) / dt;
  if (!x.allFinite() || !data.dx.allFinite()) {
    throwNumerical(what +
                   ": non-finite positions or velocities after the solve; the previous "
                   "state is kept");
  }
  data.x.swap(x);
  data.v.swap(data.dx);
  for (int i = 0; i < model.numDofs(); ++i) {
    if (model.dof_fixed[i]) data.v[i] = 0.0;
  }
  ++data.step_index;
  data.last_stats = st;
  return st;
}

LinearizedSystem linearize(const FemModel& model, FemData& data, double dt,
                           const Eigen::Ref<const VecX>& f_ext) {
  checkStepArguments(model, dt, f_ext, "fem::linearize");
  Eigen::SparseMatrix<double>& A = data.system_matrix;
  model.elastic.evaluate(data.x, data.gradient, &A, model.projection, data.elastic_ws);
  // A = (1/dt^2 + alpha/dt) M + (1 + beta/dt) K
  const double wm = 1.0 / (dt * dt) + model.rayleigh_alpha_per_s / dt;
  const double wk = 1.0 + model.rayleigh_beta_s / dt;
  double* a = A.valuePtr();
  const int nnz = static_cast<int>(A.nonZeros());
  for (int k = 0; k < nnz; ++k) a[k] = wk * a[k] + wm * model.mass_values[k];
  for (int k : model.fixed_offdiagonal_slots) a[k] = 0.0;
  for (int k : model.fixed_diagonal_slots) a[k] = 1.0;
  // b = M v / dt - grad Psi + f
  massTimes(model, data.v, data.rhs);
  data.rhs /= dt;
  data.rhs -= data.gradient;
  data.rhs += model.gravity_force_W;
  if (f_ext.size() != 0) data.rhs += f_ext;
  for (int i = 0; i < model.numDofs(); ++i) {
    if (model.dof_fixed[i]) data.rhs[i] = 0.0;
  }
  data.factor.factorize(A);
  return {A, data.rhs, dt};
}

Eigen::MatrixXd solveLinearized(FemData& data, const Eigen::Ref<const Eigen::MatrixXd>& B) {
  return data.factor.solve(B);
}

void applyStep(const FemModel& model, FemData& data, double dt, const Eigen::Ref<const VecX>& dx) {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throwBadInput("fem::applyStep: dt = " + std::to_string(dt) + " s, expected > 0");
  }
  if (dx.size() != model.numDofs()) {
    throwBadInput("fem::applyStep: dx has " + std::to_string(dx.size()) +
                  " entries, expected 3 #V = " + std::to_string(model.numDofs()));
  }
  if (!dx.allFinite()) {
    throwNumerical("FEM step " + std::to_string(data.step_index) +
                   ": applyStep got a non-finite displacement; the previous state is kept");
  }
  for (int i = 0; i < model.numDofs(); ++i) {
    const double d = model.dof_fixed[i] ? 0.0 : dx[i];
    data.x[i] += d;
    data.v[i] = d / dt;
  }
  ++data.step_index;
}

}  // namespace skinbot::physics::fem
