#pragma once
/// Linear and angular momentum of the skeleton.
#include <Eigen/Core>

#include "physics/multibody/data.h"
#include "physics/multibody/model.h"

namespace skinbot::physics::multibody {

struct Momentum {
  Vec3 linear_W = Vec3::Zero();   ///< sum_k m_k v_Com_k (kg·m/s), world axes
  Vec3 angular_W = Vec3::Zero();  ///< about the world origin (kg·m²/s), world axes
};

/// Total linear momentum and angular momentum about the world origin,
///   L_O = sum_k (p_WCom_k x m_k v_Com_k + I_Com_k w_k). Runs forwardKinematics(q, v).
///   q  model.nq(),  v  model.nv()
Momentum momentum(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                  const Eigen::Ref<const VecX>& v);

}  // namespace skinbot::physics::multibody
