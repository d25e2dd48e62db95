#pragma once
/// Configuration-space integration on the manifold R^3 x S^3 x R^n and its inverse.
#include <Eigen/Core>

#include "physics/multibody/model.h"

namespace skinbot::physics::multibody {

/// q_out = q (+) dv: moves q along the tangent step dv (typically v dt), as MuJoCo's
/// mj_integratePos does for a free joint:
///   p_WR += dv[0..3] (world), R_WR <- R_WR exp([dv[3..6]]x) (rotation vector in the root frame;
///   quaternion exponential, result normalised, w >= 0 not enforced), joint angles += dv[6..].
///   q      model.nq(),  dv  model.nv(),  q_out  model.nq() (may alias q)
/// Throws Error(kBadInput) on a size mismatch.
void integrate(const Model& model, const Eigen::Ref<const VecX>& q,
               const Eigen::Ref<const VecX>& dv, Eigen::Ref<VecX> q_out);

/// dv_out = q1 (-) q0, the inverse of integrate: integrate(q0, difference(q0, q1)) = q1 (up to
/// quaternion sign). The rotation part is log(R_WR0^T R_WR1) (root frame, angle in [0, pi]).
///   q0, q1  model.nq(),  dv_out  model.nv()
void difference(const Model& model, const Eigen::Ref<const VecX>& q0,
                const Eigen::Ref<const VecX>& q1, Eigen::Ref<VecX> dv_out);

}  // namespace skinbot::physics::multibody
