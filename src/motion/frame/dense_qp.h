#pragma once
/// A dense strictly convex QP solver: the dual active-set method of Goldfarb and Idnani (1983),
/// for the small QPs of the frame-by-frame motion optimizer (30-200 variables, a few hundred
/// constraints, solved many times per frame).
///
///   min_x 1/2 x^T H x + g^T x   s.t.   A_eq x = b_eq,   A_in x >= b_in
///
/// Method: H = L L^T once; start at the unconstrained minimum -H^-1 g; keep J = L^-T Q and the
/// upper triangular R with Q^T L^-1 N = [R; 0] (N the active normals), updated with Givens
/// rotations when a constraint is added or dropped. Equalities are added first, then the most
/// violated inequality (violation over the row's norm) each round, with a primal (full) step, a
/// dual-only step or a partial step that drops the blocking multiplier. A violated constraint
/// that cannot be added (its normal lies in the span of the active normals and no active
/// inequality multiplier blocks: the dual is unbounded) proves the QP infeasible. The workspace
/// is sized before the iteration loop, which allocates nothing; the method is deterministic.
#include <string>
#include <vector>

#include "core/types.h"

namespace skinbot::motion {

/// min 1/2 x^T H x + g^T x  s.t.  A_eq x = b_eq,  A_in x >= b_in.   H symmetric positive definite
/// (the caller regularises); A_eq / A_in may have zero rows.
/// Shapes: H n x n (its lower triangle is read), g n, A_eq m_eq x n, b_eq m_eq, A_in m_in x n,
/// b_in m_in (a matrix with zero rows may also have zero columns). Units are the caller's.
struct DenseQp {
  MatX H;
  VecX g;
  MatX A_eq;
  VecX b_eq;
  MatX A_in;
  VecX b_in;
};
enum class QpStatus { kOptimal, kInfeasible, kIterationLimit, kNumerical };
struct QpOptions {
  int max_iterations = 0;   ///< 0 = 10 (n + m_in) + 100
  double tolerance = 1e-9;  ///< feasibility tolerance, relative to max(1, |b|, |A x|) per row
};
struct QpResult {
  QpStatus status = QpStatus::kNumerical;
  VecX x;                      ///< the solution (kOptimal), else the last iterate
  VecX y_eq, y_in;             ///< multipliers: H x + g = A_eq^T y_eq + A_in^T y_in, y_in >= 0
  std::vector<int> active_in;  ///< indices of active inequality rows at x
  double objective = 0;
  int iterations = 0;
  std::string message;  ///< why, in words, for kInfeasible / kIterationLimit / kNumerical
};
/// Throws Error(kBadInput) on size mismatches or non-finite data, naming the matrix; a
/// non-positive-definite H is reported as kNumerical (not thrown).
///
/// Inputs: `qp` as above (n >= 1); options.tolerance > 0, options.max_iterations >= 0 (else
/// kBadInput). Outputs: x (n), y_eq (m_eq; 0 for an equality row that is a consistent linear
/// combination of earlier rows), y_in (m_in; 0 off the active set), active_in sorted ascending,
/// objective = 1/2 x^T H x + g^T x at x, iterations = constraint additions, dual-only steps and
/// partial steps taken (each is one iteration against the limit).
QpResult solveDenseQp(const DenseQp& qp, const QpOptions& options = {});
/// Word for a status ("optimal", "infeasible", "iteration limit", "numerical").
const char* qpStatusName(QpStatus s);

}  // namespace skinbot::motion
