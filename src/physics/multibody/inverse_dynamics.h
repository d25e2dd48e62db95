#pragma once
/// Inverse dynamics by the recursive Newton-Euler algorithm (RNEA).
#include <Eigen/Core>
#include <span>

#include "physics/multibody/data.h"
#include "physics/multibody/external_forces.h"
#include "physics/multibody/model.h"

namespace skinbot::physics::multibody {

/// Generalized forces that produce the acceleration a:
///   tau = M(q) a + h(q, v) - sum_k J_k^T w_k
/// (h includes gravity model.gravity_W). Runs forwardKinematics(q, v); writes data.tau (nv) and
/// returns it.
///   q      model.nq() configuration
///   v      model.nv() generalized velocity
///   a      model.nv() generalized acceleration: [d/dt v_WR_W (m/s², world), d/dt w_WR_R
///          (rad/s², root frame), joint accelerations (rad/s²)]
///   f_ext  one LinkWrench per link, or empty for none
/// Output units: N for the root translations (world axes), N·m for the root rotations (root
/// frame axes, moment about the root origin) and the joints.
const VecX& inverseDynamics(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                            const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& a,
                            std::span<const LinkWrench> f_ext = {});

/// The RNEA on the current kinematics: precondition forwardKinematics(model, data, q, v) was
/// run. `a` is nv, or empty to mean a = 0 (then tau_out = h - sum J^T w). Writes data.A, data.F
/// and tau_out (nv).
void computeRnea(const Model& model, Data& data, const Eigen::Ref<const VecX>& a,
                 std::span<const LinkWrench> f_ext, Eigen::Ref<VecX> tau_out);

}  // namespace skinbot::physics::multibody
