#pragma once
/// Bias forces h(q, v) = C(q, v) v + g(q): Coriolis, centrifugal and gravity terms.
#include <Eigen/Core>

#include "physics/multibody/data.h"
#include "physics/multibody/model.h"

namespace skinbot::physics::multibody {

/// Bias forces h(q, v) (nv), the generalized force needed for zero acceleration without other
/// loads, so that M a + h = tau (MuJoCo's qfrc_bias; gravity model.gravity_W included). Runs
/// forwardKinematics(q, v), writes data.h and returns it. Units as inverseDynamics' output.
///   q  model.nq() configuration,  v  model.nv() generalized velocity.
const VecX& biasForces(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                       const Eigen::Ref<const VecX>& v);

/// As above on the current kinematics: precondition forwardKinematics(model, data, q, v) was run.
void computeBiasForces(const Model& model, Data& data);

}  // namespace skinbot::physics::multibody
