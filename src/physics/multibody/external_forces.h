#pragma once
/// External wrenches on links and their generalized forces sum_k J_k^T w_k.
#include <Eigen/Core>
#include <span>

#include "physics/multibody/data.h"
#include "physics/multibody/model.h"

namespace skinbot::physics::multibody {

/// A wrench applied to one link: a force through a point fixed in the link plus a pure torque,
/// both in world axes. Defaults: no load.
struct LinkWrench {
  Vec3 force_W = Vec3::Zero();   ///< force (N), world axes
  Vec3 torque_W = Vec3::Zero();  ///< pure torque (N·m), world axes
  Vec3 p_LP = Vec3::Zero();      ///< point of application in the link frame L (m)
};

/// Generalized force of external wrenches, tau_out = sum_k J_k(p_LP)^T [force_W; torque_W]
/// with J_k the linkJacobian of link k at its wrench's point (nv; N for the root translations,
/// N·m for the root rotations (root frame axes) and the joints).
///   f_ext    one wrench per link (size numLinks), or empty for none (tau_out = 0)
///   tau_out  nv output (may be data.tau_ext)
/// Precondition: forwardKinematics(model, data, q) was run. Uses data.F as workspace.
void computeGeneralizedExternalForces(const Model& model, Data& data,
                                      std::span<const LinkWrench> f_ext, Eigen::Ref<VecX> tau_out);

/// Spatial force [n_O; f] (world axes, about the origin) of a wrench on link k (data.R_WL[k] and
/// data.p_WL[k] give the point's world position).
Vec6 spatialForceAtOrigin(const Data& data, int link, const LinkWrench& w);

/// Throws Error(kBadInput) naming `function` unless f_ext is empty or has one entry per link.
void checkWrenchCount(const Model& model, std::span<const LinkWrench> f_ext, const char* function);

}  // namespace skinbot::physics::multibody
