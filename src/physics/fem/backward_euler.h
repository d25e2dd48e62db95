#pragma once
/// Backward-Euler time stepping of a FemModel as incremental-potential minimization, and the
/// linearized step the coupling code condenses.
///
/// One step from (x_n, v_n) with step dt minimizes over x
///   E(x) = 1/(2 dt^2) |x - x_hat|^2_M + Psi(x) + alpha/(2 dt) |x - x_n|^2_M
///          + beta/(2 dt) (x - x_n)^T K_n (x - x_n) - (f_ext + M g) . x,   x_hat = x_n + dt v_n
/// (K_n: PSD-projected stiffness at x_n, so D = alpha M + beta K_n is Rayleigh damping), then
/// sets x_{n+1} = argmin, v_{n+1} = (x_{n+1} - x_n) / dt. Fixed vertices keep their x_n (the
/// caller may move them between steps to drive them) and get zero velocity.
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "core/types.h"
#include "physics/fem/fem_data.h"
#include "physics/fem/fem_model.h"

namespace skinbot::physics::fem {

/// Advances data by one backward-Euler step.
///   dt      time step (s), > 0
///   f_ext   3 #V external forces (N, world) held constant over the step, or empty for none
/// Returns the step's statistics (also stored in data.last_stats); increments data.step_index.
/// Throws Error(kBadInput) for bad arguments and Error(kNumerical) with the step index and the
/// reason on non-finite values or an unfactorizable system; data.x and data.v are then unchanged.
StepStats step(const FemModel& model, FemData& data, double dt,
               const Eigen::Ref<const VecX>& f_ext = VecX(), const NewtonOptions& options = {});

/// The backward-Euler step linearized at the current state (one Newton step from x_n):
///   A_d dx = b_d,  A_d = M/dt^2 + D/dt + K(x_n),  b_d = M v_n / dt - grad Psi(x_n) + f_ext + M g
/// with dx = x_{n+1} - x_n (m), D = alpha M + beta K(x_n) and K the PSD-projected stiffness.
/// Rows and columns of fixed dofs are the identity's and b_d is 0 there.
struct LinearizedSystem {
  const Eigen::SparseMatrix<double>& A_lower;  ///< 3 #V by 3 #V lower triangle of A_d (N/m)
  const VecX& b;                               ///< 3 #V right-hand side b_d (N)
  double dt;                                   ///< the step it was built for (s)
};

/// Builds A_d and b_d at (data.x, data.v) into data.system_matrix and data.rhs and factorizes
/// A_d into data.factor, so that solveLinearized() can be called for any number of right-hand
/// sides. The returned references stay valid until the next step(), linearize() or
/// solveStatic() on `data`.
///   dt, f_ext  as for step()
/// Throws Error(kNumerical) naming the tet if data.x has an inverted tet.
LinearizedSystem linearize(const FemModel& model, FemData& data, double dt,
                           const Eigen::Ref<const VecX>& f_ext = VecX());

/// X = A_d^-1 B with the factor of the last linearize().
///   B  3 #V by k (k >= 1);  returns 3 #V by k
[[nodiscard]] Eigen::MatrixXd solveLinearized(FemData& data,
                                              const Eigen::Ref<const Eigen::MatrixXd>& B);

/// Commits a step computed outside (e.g. by the coupled solver from the linearized system):
/// x += dx, v = dx / dt, step_index += 1. Entries of dx on fixed dofs are ignored (they stay).
/// Throws Error(kNumerical) (state unchanged) if dx is not finite, Error(kBadInput) on sizes.
void applyStep(const FemModel& model, FemData& data, double dt, const Eigen::Ref<const VecX>& dx);

}  // namespace skinbot::physics::fem
