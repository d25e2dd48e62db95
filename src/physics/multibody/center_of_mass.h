#pragma once
/// Whole-robot centre of mass and its Jacobian.
#include <Eigen/Core>

#include "physics/multibody/data.h"
#include "physics/multibody/model.h"

namespace skinbot::physics::multibody {

/// Centre of mass of all links in world (m), written to data.com and returned.
///   q  model.nq() configuration (runs forwardKinematics(q) positions).
const Vec3& centerOfMass(const Model& model, Data& data, const Eigen::Ref<const VecX>& q);

/// Jacobian of the centre of mass, d com / dt = Jcom v (3 x nv, world axes), written to
/// data.Jcom and returned; also sets data.com, data.subtree_mass and data.subtree_mc.
///   q  model.nq() configuration (runs forwardKinematics(q) positions).
const MatX& comJacobian(const Model& model, Data& data, const Eigen::Ref<const VecX>& q);

}  // namespace skinbot::physics::multibody
