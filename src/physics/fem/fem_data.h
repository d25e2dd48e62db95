#pragma once
/// FemData: the mutable state and workspaces of one FemModel (MuJoCo/Pinocchio-style Data),
/// sized once by its constructor so that steps do not allocate; plus the Newton options and the
/// per-step statistics shared by the implicit solvers.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <limits>
#include <vector>

#include "core/types.h"
#include "physics/fem/elastic_energy.h"
#include "physics/fem/fem_model.h"
#include "physics/linalg/sparse_cholesky.h"

namespace skinbot::physics::fem {

/// Newton solver settings (backward-Euler steps and static equilibrium).
struct NewtonOptions {
  int max_iterations = 50;  ///< Newton iterations per solve, >= 1
  /// Converged when the largest free-dof residual |dE/dx| is at most this (N), or ...
  double residual_tolerance_n = 1e-12;
  /// ... when the largest entry of a Newton step is at most this (m); that step is taken.
  double step_tolerance_m = 1e-10;
  double armijo_c = 1e-4;             ///< sufficient-decrease constant, in (0, 0.5)
  int max_line_search_halvings = 20;  ///< backtracking steps before the residual fallback
};

/// What one solve did, for logs and the reports.
struct StepStats {
  int step_index = 0;            ///< FemData::step_index when the solve started
  int iterations = 0;            ///< Newton iterations (factorizations)
  int line_search_halvings = 0;  ///< total step halvings
  int regularizations = 0;       ///< diagonal shifts added because a factorization failed
  /// Full steps accepted because they lowered the residual when the energy decrease was below
  /// the energy's round-off (Armijo could not decide).
  int residual_fallbacks = 0;
  bool converged = false;
  double residual_n = std::numeric_limits<double>::quiet_NaN();  ///< last max |dE/dx| (N)
  double newton_decrement = 0.0;  ///< sqrt(g^T H^-1 g) of the last Newton step (J^0.5)
  double last_step_m = 0.0;       ///< max |dx| of the last step taken (m)
  double energy_j = 0.0;          ///< incremental potential at the last evaluated iterate (J)
  double assembly_s = 0.0;        ///< gradient + Hessian assembly
  double factorization_s = 0.0;   ///< CHOLMOD numeric factorization (symbolic reused)
  double solve_s = 0.0;           ///< triangular solves
  double line_search_s = 0.0;     ///< energy evaluations of the line search
  double total_s = 0.0;
};

/// The terms of an incremental potential
///   E(x) = Psi(x) + w_i/2 |x - x_hat|^2_M + w_a/2 |x - x_ref|^2_M
///          + w_b/2 (x - x_ref)^T K_ref (x - x_ref) - f . (x - x_ref)
/// For backward Euler with step dt: w_i = 1/dt^2, w_a = alpha/dt, w_b = beta/dt, x_hat = x_n +
/// dt v_n, x_ref = x_n, K_ref = K(x_n) PSD-projected. A static solve uses w_i = w_a = w_b = 0
/// and x_ref = the start positions. (The -f . x_ref constant only improves round-off.)
struct IncrementalPotentialTerms {
  double inertia_weight = 0.0;            ///< w_i (1/s^2)
  double mass_damping_weight = 0.0;       ///< w_a (1/s^2)
  double stiffness_damping_weight = 0.0;  ///< w_b (dimensionless)
  VecX x_hat;                             ///< 3 #V (m)
  VecX x_ref;                             ///< 3 #V (m)
  VecX force;                             ///< 3 #V total external force incl. gravity (N)
  std::vector<double> stiffness_ref;      ///< K_ref on the Hessian pattern (N/m)
};

struct FemData {
  /// State at rest (x = rest positions, v = 0) with every workspace sized for `model`.
  explicit FemData(const FemModel& model);

  VecX x;                ///< 3 #V positions (m, world)
  VecX v;                ///< 3 #V velocities (m/s, world)
  int step_index = 0;    ///< number of completed steps
  StepStats last_stats;  ///< statistics of the most recent solve

  // ---- workspaces (sizes fixed by the constructor) ----
  IncrementalPotentialTerms terms;
  ElasticEnergy::Workspace elastic_ws;
  /// System matrix (lower triangle, the model's Hessian pattern): Newton's Hessian, or A_d after
  /// linearize(). The factor below is of this matrix.
  Eigen::SparseMatrix<double> system_matrix;
  linalg::SparseCholesky factor;  ///< symbolic analysis reused across iterations and steps
  VecX gradient, gradient_trial, dx, x_iterate, x_trial, scratch, scratch2, rhs;
};

}  // namespace skinbot::physics::fem
