#pragma once
/// Solves an NlpProblem with Ipopt. This pair is the only place that includes Ipopt's headers
/// (CONVENTIONS rule 10); problem code sees only motion/nlp_problem.h and this header.
#include <string>

#include "core/types.h"
#include "motion/nlp_problem.h"

namespace skinbot::motion {

/// Multipliers of an NLP solution (Ipopt's sign convention: the Lagrangian is
/// f + lambda^T g - z_L^T (x - x_L) + z_U^T (x - x_U)).
struct NlpMultipliers {
  VecX lambda;  ///< m: constraint multipliers
  VecX z_l;     ///< n: lower-bound multipliers (>= 0)
  VecX z_u;     ///< n: upper-bound multipliers (>= 0)
  [[nodiscard]] bool empty() const { return lambda.size() == 0 && z_l.size() == 0; }
};

struct IpoptOptions {
  int max_iter = 500;             ///< iteration limit (> 0)
  double tol = 1e-8;              ///< Ipopt's relative convergence tolerance (> 0)
  double constr_viol_tol = 1e-6;  ///< absolute constraint violation accepted at convergence
  double acceptable_tol = 1e-5;   ///< "solved to acceptable level" tolerance
  int print_level = 0;            ///< Ipopt's print level, 0 (silent) .. 12
  /// Time limit (s); 0 = none. Ipopt 3.11 (Debian 12) has only a CPU-time limit, so this is
  /// passed as max_cpu_time (single-threaded solves: CPU time ~ wall time).
  double max_wall_time_s = 0;
  /// Warm start: a starting point (n) replacing the problem's initialPoint, and optionally its
  /// multipliers (then Ipopt's warm_start_init_point is used). Empty = cold start.
  VecX x_start;
  NlpMultipliers multipliers_start;
  /// Initial barrier parameter for warm starts with multipliers (small keeps the point).
  double warm_start_mu = 1e-6;
  /// "exact" uses NlpProblem::hessianValues; "limited-memory" uses L-BFGS.
  std::string hessian = "exact";
  std::string linear_solver;  ///< Ipopt's linear_solver; empty = Ipopt's default (MUMPS)
};

struct IpoptResult {
  std::string status;       ///< Ipopt's return status in words, e.g. "Solve_Succeeded"
  bool success = false;     ///< Solve_Succeeded or Solved_To_Acceptable_Level
  bool infeasible = false;  ///< Ipopt reported the problem locally infeasible
  int iterations = 0;
  double seconds = 0;    ///< wall time of the solve (s)
  double objective = 0;  ///< f at x
  VecX x;                ///< n: the final point
  NlpMultipliers multipliers;
  /// Largest violation of the constraint and variable bounds at x (units of g and x).
  double max_constraint_violation = 0;
};

/// Runs Ipopt on `problem` from its initial point (or options.x_start). Returns the final point
/// and status whatever Ipopt's outcome (check `success`); throws Error(kBadInput) when the
/// options are out of range or x_start / the multipliers have the wrong size, and
/// Error(kNumerical) when Ipopt cannot be set up at all.
IpoptResult solveWithIpopt(NlpProblem& problem, const IpoptOptions& options = {});

/// Largest bound violation of g and x: max over rows of max(g_L - g, g - g_U, 0) and the same
/// for x against x_L, x_U.
double maxBoundViolation(NlpProblem& problem, const Eigen::Ref<const VecX>& x);

}  // namespace skinbot::motion
