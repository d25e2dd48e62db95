#pragma once
/// The solver boundary (CONVENTIONS rule 10): a sparse nonlinear program
///
///   min_x f(x)   subject to   x_L <= x <= x_U,   g_L <= g(x) <= g_U
///
/// described without any solver header. motion/ipopt_solver is the one adapter that hands it to
/// Ipopt. Bounds beyond +-kNlpInfinity mean "none"; an equality row has g_L == g_U.
/// Sparse matrices are given as triplets: a structure (row, column) fixed for the problem's
/// lifetime and values in the same order. The Hessian of the Lagrangian
///   H = sigma_f * d2f/dx2 + sum_j lambda_j d2g_j/dx2
/// is given as its lower triangle (row >= column).
#include <Eigen/Core>
#include <vector>

#include "core/types.h"

namespace skinbot::motion {

/// Bounds at or beyond this magnitude are treated as infinite.
inline constexpr double kNlpInfinity = 1e19;

/// Number of variables, constraints and non-zeros of an NlpProblem.
struct NlpSizes {
  int n = 0;         ///< variables
  int m = 0;         ///< constraints
  int jac_nnz = 0;   ///< non-zeros of dg/dx (m x n)
  int hess_nnz = 0;  ///< non-zeros of the Hessian's lower triangle (n x n)
};

/// An abstract sparse NLP. Every evaluation receives the full point x (n); `new_x` is false when
/// x equals the previous call's, so implementations may reuse cached work. Evaluations return
/// false when they cannot evaluate at x (the solver then backtracks).
class NlpProblem {
 public:
  virtual ~NlpProblem() = default;

  [[nodiscard]] virtual NlpSizes sizes() const = 0;
  /// Variable bounds x_L, x_U (n each) and constraint bounds g_L, g_U (m each).
  virtual void bounds(Eigen::Ref<VecX> x_l, Eigen::Ref<VecX> x_u, Eigen::Ref<VecX> g_l,
                      Eigen::Ref<VecX> g_u) const = 0;
  /// The starting point (n).
  virtual void initialPoint(Eigen::Ref<VecX> x0) const = 0;

  /// f(x).
  virtual bool objective(const Eigen::Ref<const VecX>& x, bool new_x, double& f) = 0;
  /// grad f(x) (n).
  virtual bool gradient(const Eigen::Ref<const VecX>& x, bool new_x, Eigen::Ref<VecX> grad) = 0;
  /// g(x) (m).
  virtual bool constraints(const Eigen::Ref<const VecX>& x, bool new_x, Eigen::Ref<VecX> g) = 0;
  /// Jacobian structure: rows and cols (jac_nnz each), 0-based, fixed.
  virtual void jacobianStructure(std::vector<int>& rows, std::vector<int>& cols) const = 0;
  /// Jacobian values (jac_nnz) in the order of jacobianStructure.
  virtual bool jacobianValues(const Eigen::Ref<const VecX>& x, bool new_x,
                              Eigen::Ref<VecX> values) = 0;
  /// Hessian-of-the-Lagrangian structure, lower triangle (rows[k] >= cols[k]), hess_nnz each.
  virtual void hessianStructure(std::vector<int>& rows, std::vector<int>& cols) const = 0;
  /// Hessian values (hess_nnz) of sigma_f * f + lambda^T g at x; lambda has m entries.
  virtual bool hessianValues(const Eigen::Ref<const VecX>& x, bool new_x, double sigma_f,
                             const Eigen::Ref<const VecX>& lambda, Eigen::Ref<VecX> values) = 0;
};

}  // namespace skinbot::motion
