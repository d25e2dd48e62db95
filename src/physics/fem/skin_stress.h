#pragma once
/// Stress read-outs of a deformed skin for reports: von Mises of the Cauchy stress.
#include "core/types.h"
#include "physics/fem/fem_model.h"

namespace skinbot::physics::fem {

/// Per tet: von Mises equivalent of the Cauchy stress sigma = P F^T / J (Pa, >= 0).
///   x  3 #V current positions (m)
VecX tetVonMisesPa(const FemModel& model, const Eigen::Ref<const VecX>& x);

/// Per vertex: rest-volume-weighted average of the incident tets' von Mises stress (Pa).
VecX vertexVonMisesPa(const FemModel& model, const Eigen::Ref<const VecX>& x);

}  // namespace skinbot::physics::fem
