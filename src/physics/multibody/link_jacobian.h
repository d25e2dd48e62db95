#pragma once
/// Geometric Jacobian of a point fixed in a link.
#include <Eigen/Core>

#include "physics/multibody/data.h"
#include "physics/multibody/model.h"

namespace skinbot::physics::multibody {

/// Jacobian of a point P fixed in link `link`, consistent with the generalized velocity v:
///   J v = [v_WP_W; w_WL_W]   (6 x nv)
/// rows 0..2: linear velocity of P in world (m/s), rows 3..5: angular velocity of the link in
/// world (rad/s). The root's angular columns map the root-frame angular velocity w_WR_R (so
/// they are R_WR's columns), its linear columns the world velocity of the root origin.
/// Columns of joints that are not ancestors of `link` are zero.
///   link  in [0, numLinks)
///   p_LP  the point in the link frame L (m)
///   J     6 x nv output
/// Precondition: forwardKinematics(model, data, q) has been called for the state of interest.
/// Throws Error(kBadInput) on a bad link index or a size mismatch.
void linkJacobian(const Model& model, const Data& data, int link, const Vec3& p_LP,
                  Eigen::Ref<MatX> J);

/// As above, written to data.J (6 x nv) and returned.
const MatX& linkJacobian(const Model& model, Data& data, int link, const Vec3& p_LP);

}  // namespace skinbot::physics::multibody
