#include "physics/fem/incremental_potential.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "core/log.h"

namespace skinbot::physics::fem {
namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Index of the first non-finite entry, or -1.
int firstNonFinite(const VecX& v) {
  for (int i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) return i;
  }
  return -1;
}

/// Adds the quadratic terms' values and gradients; returns their energy.
///   gradient  if not null, += their gradient
double addQuadraticTerms(const FemModel& model, FemData& data, const Eigen::Ref<const VecX>& x,
                         VecX* gradient) {
  const IncrementalPotentialTerms& t = data.terms;
  double e = 0.0;
  VecX& d = data.scratch;
  VecX& Md = data.scratch2;
  if (t.inertia_weight > 0.0) {
    d = x - t.x_hat;
    massTimes(model, d, Md);
    e += 0.5 * t.inertia_weight * d.dot(Md);
    if (gradient) *gradient += t.inertia_weight * Md;
  }
  if (t.mass_damping_weight > 0.0 || t.stiffness_damping_weight > 0.0) {
    d = x - t.x_ref;
    if (t.mass_damping_weight > 0.0) {
      massTimes(model, d, Md);
      e += 0.5 * t.mass_damping_weight * d.dot(Md);
      if (gradient) *gradient += t.mass_damping_weight * Md;
    }
    if (t.stiffness_damping_weight > 0.0) {
      model.elastic.hessianPattern().multiplySymmetric(t.stiffness_ref.data(), d, Md);
      e += 0.5 * t.stiffness_damping_weight * d.dot(Md);
      if (gradient) *gradient += t.stiffness_damping_weight * Md;
    }
  }
  // -f . (x - x_ref): the constant -f . x_ref is dropped so round-off does not grow with the
  // distance from the world origin.
  e -= t.force.dot(x - t.x_ref);
  if (gradient) *gradient -= t.force;
  return e;
}

}  // namespace

double incrementalPotentialValue(const FemModel& model, FemData& data,
                                 const Eigen::Ref<const VecX>& x) {
  const double elastic = model.elastic.value(x);
  if (!std::isfinite(elastic)) return std::numeric_limits<double>::infinity();
  return elastic + addQuadraticTerms(model, data, x, nullptr);
}

double incrementalPotentialGradientHessian(const FemModel& model, FemData& data,
                                           const Eigen::Ref<const VecX>& x, VecX& gradient,
                                           Eigen::SparseMatrix<double>* hessian) {
  double e = model.elastic.evaluate(x, gradient, hessian, model.projection, data.elastic_ws);
  e += addQuadraticTerms(model, data, x, &gradient);
  for (int i = 0; i < model.numDofs(); ++i) {
    if (model.dof_fixed[i]) gradient[i] = 0.0;
  }
  if (hessian) {
    const IncrementalPotentialTerms& t = data.terms;
    double* h = hessian->valuePtr();
    const int nnz = static_cast<int>(hessian->nonZeros());
    const double wm = t.inertia_weight + t.mass_damping_weight;
    if (wm > 0.0) {
      const double* m = model.mass_values.data();
      for (int k = 0; k < nnz; ++k) h[k] += wm * m[k];
    }
    if (t.stiffness_damping_weight > 0.0) {
      const double* kr = t.stiffness_ref.data();
      for (int k = 0; k < nnz; ++k) h[k] += t.stiffness_damping_weight * kr[k];
    }
    for (int k : model.fixed_offdiagonal_slots) h[k] = 0.0;
    for (int k : model.fixed_diagonal_slots) h[k] = 1.0;
  }
  return e;
}

StepStats minimizeIncrementalPotential(const FemModel& model, FemData& data, VecX& x,
                                       const NewtonOptions& options, const std::string& what) {
  if (options.max_iterations < 1 || !(options.armijo_c > 0.0 && options.armijo_c < 0.5) ||
      options.max_line_search_halvings < 0) {
    throwBadInput(what +
                  ": invalid NewtonOptions (max_iterations >= 1, 0 < armijo_c < 0.5, "
                  "max_line_search_halvings >= 0 expected)");
  }
  const auto t_start = std::chrono::steady_clock::now();
  StepStats st;
  st.step_index = data.step_index;
  VecX& g = data.gradient;
  VecX& dx = data.dx;
  VecX& xt = data.x_trial;
  Eigen::SparseMatrix<double>& H = data.system_matrix;
  bool stopped = false;
  for (int it = 0; it < options.max_iterations && !stopped; ++it) {
    auto t0 = std::chrono::steady_clock::now();
    const double E = incrementalPotentialGradientHessian(model, data, x, g, &H);
    st.assembly_s += secondsSince(t0);
    st.energy_j = E;
    if (const int bad = firstNonFinite(g); bad >= 0 || !std::isfinite(E)) {
      throwNumerical(what + ": non-finite " + (bad >= 0 ? "gradient" : "energy") +
                     " at Newton iteration " + std::to_string(it) +
                     (bad >= 0 ? " (vertex " + std::to_string(bad / 3) + ")" : std::string()) +
                     "; the previous state is kept");
    }
    st.residual_n = g.lpNorm<Eigen::Infinity>();
    if (st.residual_n <= options.residual_tolerance_n) {
      st.converged = true;
      break;
    }
    // Factorize; the projected Hessian is PSD, so a failure means a (near-)singular static
    // system: add a growing diagonal shift on free dofs.
    t0 = std::chrono::steady_clock::now();
    bool ok = data.factor.tryFactorize(H);
    if (!ok) {
      double max_diag = 0.0;
      for (int i = 0; i < model.numDofs(); ++i) {
        if (!model.dof_fixed[i]) {
          max_diag = std::max(
              max_diag, std::abs(H.valuePtr()[model.elastic.hessianPattern().diagonalSlot(i)]));
        }
      }
      double shift = 1e-10 * std::max(max_diag, 1e-300);
      double added = 0.0;
      for (int attempt = 0; attempt < 8 && !ok; ++attempt, shift *= 100.0) {
        for (int i = 0; i < model.numDofs(); ++i) {
          if (!model.dof_fixed[i]) {
            H.valuePtr()[model.elastic.hessianPattern().diagonalSlot(i)] += shift - added;
          }
        }
        added = shift;
        ++st.regularizations;
        ok = data.factor.tryFactorize(H);
      }
      if (!ok) {
        throwNumerical(what + ": Newton iteration " + std::to_string(it) +
                       ": the system matrix is not positive definite even with a diagonal "
                       "shift: " +
                       data.factor.failureMessage());
      }
      log::warn(what + ": added a diagonal shift of " + std::to_string(added) +
                " N/m to factorize the Newton system at iteration " + std::to_string(it));
    }
    st.factorization_s += secondsSince(t0);
    t0 = std::chrono::steady_clock::now();
    data.factor.solve(g, dx);
    dx = -dx;
    st.solve_s += secondsSince(t0);
    ++st.iterations;
    if (const int bad = firstNonFinite(dx); bad >= 0) {
      throwNumerical(what + ": non-finite Newton step at iteration " + std::to_string(it) +
                     " (vertex " + std::to_string(bad / 3) + "); the previous state is kept");
    }
    const double decrement2 = -g.dot(dx);
    st.newton_decrement = std::sqrt(std::max(decrement2, 0.0));
    const double step_inf = dx.lpNorm<Eigen::Infinity>();
    if (step_inf <= options.step_tolerance_m) {
      x += dx;
      st.last_step_m = step_inf;
      st.converged = true;
      break;
    }
    if (!(decrement2 > 0.0)) {
      log::warn(what + ": Newton direction is not a descent direction at iteration " +
                std::to_string(it) + " (round-off); stopping");
      break;
    }
    // Backtracking line search on E (rejects inverted elements: E = +infinity there).
    t0 = std::chrono::steady_clock::now();
    double alpha = 1.0;
    bool accepted = false;
    for (int h = 0; h <= options.max_line_search_halvings; ++h) {
      xt = x + alpha * dx;
      const double Et = incrementalPotentialValue(model, data, xt);
      if (Et <= E - options.armijo_c * alpha * decrement2) {
        accepted = true;
        break;
      }
      alpha *= 0.5;
      ++st.line_search_halvings;
    }
    st.line_search_s += secondsSince(t0);
    if (!accepted && decrement2 <= 1e-13 * std::max(std::abs(E), 1e-300)) {
      // The predicted decrease is below the round-off of E: converged to machine precision.
      xt = x + dx;
      if (std::isfinite(incrementalPotentialValue(model, data, xt))) {
        x.swap(xt);
        st.last_step_m = step_inf;
      }
      st.converged = true;
      break;
    }
    if (!accepted) {
      // Near convergence the decrease g.dx can fall below the round-off of E (positions far
      // from the origin limit the precision of F). Gradients stay accurate there, so accept the
      // full step if it lowers the residual.
      t0 = std::chrono::steady_clock::now();
      xt = x + dx;
      if (std::isfinite(incrementalPotentialValue(model, data, xt))) {
        incrementalPotentialGradientHessian(model, data, xt, data.gradient_trial, nullptr);
        accepted = data.gradient_trial.allFinite() &&
                   data.gradient_trial.lpNorm<Eigen::Infinity>() < st.residual_n;
      }
      st.assembly_s += secondsSince(t0);
      if (accepted) {
        ++st.residual_fallbacks;
        alpha = 1.0;
      }
    }
    if (!accepted) {
      log::warn(what + ": line search found no decrease at iteration " + std::to_string(it) +
                " (residual " + std::to_string(st.residual_n) + " N); stopping");
      stopped = true;
      break;
    }
    x.swap(xt);
    st.last_step_m = alpha * step_inf;
  }
  if (!st.converged && !stopped) {
    log::warn(what + ": Newton did not converge in " + std::to_string(options.max_iterations) +
              " iterations (residual " + std::to_string(st.residual_n) + " N)");
  }
  st.total_s = secondsSince(t_start);
  return st;
}

}  // namespace skinbot::physics::fem
