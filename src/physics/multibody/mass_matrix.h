#pragma once
/// Joint-space mass matrix by the composite rigid body algorithm (CRBA).
#include <Eigen/Core>

#include "physics/multibody/data.h"
#include "physics/multibody/model.h"

namespace skinbot::physics::multibody {

/// Mass matrix M(q) (nv x nv, symmetric positive definite, both triangles filled) such that the
/// kinetic energy is 0.5 v^T M v, in the units of v (kg, kg·m, kg·m²). Runs
/// forwardKinematics(q) positions, writes data.M (and data.Ic) and returns data.M.
///   q  model.nq() configuration.
const MatX& massMatrix(const Model& model, Data& data, const Eigen::Ref<const VecX>& q);

/// The CRBA on the current kinematics: precondition forwardKinematics(model, data, q) was run.
/// Writes data.Ic and data.M.
void computeMassMatrix(const Model& model, Data& data);

}  // namespace skinbot::physics::multibody
