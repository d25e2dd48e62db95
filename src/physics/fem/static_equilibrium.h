#pragma once
/// Static equilibrium of a FemModel: minimizes Psi(x) - (f_ext + M g) . x over the free dofs with
/// the same Newton solver as the time stepper (fixed vertices stay at data.x).
#include <Eigen/Core>

#include "core/types.h"
#include "physics/fem/fem_data.h"
#include "physics/fem/fem_model.h"

namespace skinbot::physics::fem {

/// Solves for static equilibrium starting from data.x; on return data.x is the equilibrium and
/// data.v = 0 (data.step_index is not changed).
///   f_ext  3 #V external forces (N, world), or empty
/// Throws Error(kBadInput) on sizes and Error(kNumerical) if the solve fails (data unchanged).
/// A factorization failure of a (near-)singular system, e.g. too few fixed vertices, is retried
/// with a diagonal shift (StepStats::regularizations counts these).
StepStats solveStatic(const FemModel& model, FemData& data,
                      const Eigen::Ref<const VecX>& f_ext = VecX(),
                      const NewtonOptions& options = {});

}  // namespace skinbot::physics::fem
