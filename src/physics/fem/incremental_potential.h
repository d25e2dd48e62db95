#pragma once
/// The incremental potential of an implicit step (see IncrementalPotentialTerms in fem_data.h)
/// as an energy object (value; gradient and Hessian), and its minimization by Newton's method
/// with a backtracking (Armijo) line search on the PSD-projected Hessian, factorized by CHOLMOD
/// with the symbolic analysis reused across iterations and calls.
///
/// Fixed (Dirichlet) dofs: their gradient entries are 0 and their rows and columns of the
/// Hessian are those of the identity, so Newton steps never move them.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <string>

#include "core/types.h"
#include "physics/fem/fem_data.h"
#include "physics/fem/fem_model.h"

namespace skinbot::physics::fem {

/// E(x) (J) for the terms in data.terms; +infinity if a tet is inverted.
///   x  3 #V positions (m); must not be data.scratch or data.scratch2 (used as workspace)
[[nodiscard]] double incrementalPotentialValue(const FemModel& model, FemData& data,
                                               const Eigen::Ref<const VecX>& x);

/// E(x), its gradient (3 #V, N; zero on fixed dofs) and, if `hessian` is not null, the lower
/// triangle of its PSD-projected Hessian (N/m) on the model's pattern, with identity rows on
/// fixed dofs. Throws Error(kNumerical) naming the tet if one is inverted.
double incrementalPotentialGradientHessian(const FemModel& model, FemData& data,
                                           const Eigen::Ref<const VecX>& x, VecX& gradient,
                                           Eigen::SparseMatrix<double>* hessian);

/// Minimizes E over x by Newton's method, starting from `x` (overwritten with the result).
/// Uses data.terms and data's workspaces; does not change data.x, data.v or data.step_index.
/// `what` names the solve in messages (e.g. "FEM step 12").
/// Throws Error(kNumerical) naming `what`, the iteration and the reason when the gradient or the
/// step becomes non-finite or the system cannot be factorized.
StepStats minimizeIncrementalPotential(const FemModel& model, FemData& data, VecX& x,
                                       const NewtonOptions& options, const std::string& what);

}  // namespace skinbot::physics::fem
