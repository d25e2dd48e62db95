#pragma once
/// Kinetic and potential energy of the skeleton.
#include <Eigen/Core>

#include "physics/multibody/data.h"
#include "physics/multibody/model.h"

namespace skinbot::physics::multibody {

/// Kinetic energy sum_k (0.5 m_k |v_Com_k|^2 + 0.5 w_k^T I_Com_k w_k) (J), from the link
/// velocities (equals 0.5 v^T M(q) v). Runs forwardKinematics(q, v).
///   q  model.nq(),  v  model.nv()
double kineticEnergy(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                     const Eigen::Ref<const VecX>& v);

/// Gravitational potential energy -sum_k m_k g . p_WCom_k (J), zero when every COM is at the
/// world origin. Runs forwardKinematics(q).
///   q  model.nq()
double potentialEnergy(const Model& model, Data& data, const Eigen::Ref<const VecX>& q);

}  // namespace skinbot::physics::multibody
