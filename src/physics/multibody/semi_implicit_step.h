#pragma once
/// One semi-implicit Euler step of the skeleton (DESIGN.md: M_r and f_r at the start of the
/// step; joint damping implicit), the same scheme as MuJoCo's Euler integrator.
#include <Eigen/Core>
#include <span>

#include "physics/multibody/data.h"
#include "physics/multibody/external_forces.h"
#include "physics/multibody/model.h"

namespace skinbot::physics::multibody {

/// Advances (q, v) by dt_s:
///   (M(q) + dt D) (v+ - v) = dt (tau + sum_k J_k(q)^T w_k - h(q, v) - D v)
///   q+ = integrate(q, v+ dt)
/// with M, h, J evaluated at the start of the step and D = diag(data.damping) the joint
/// viscous damping (taken implicitly, so any damping is stable). Torque limits are not applied.
///   q, v   model.nq(), model.nv() state at the start of the step
///   tau    model.nv() applied generalized forces (units as forwardDynamics)
///   dt_s   time step (s), > 0
///   f_ext  one LinkWrench per link (world-axis force/torque at a link point), or empty
///   q_next, v_next  outputs (model.nq(), model.nv()); may alias q and v
/// Writes data.M, data.h, data.tau_ext, data.M_factor, data.rhs, data.dv. Throws
/// Error(kBadInput) for dt_s <= 0 or a size mismatch and Error(kNumerical) when v+ is not
/// finite.
void semiImplicitStep(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                      const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& tau,
                      double dt_s, std::span<const LinkWrench> f_ext, Eigen::Ref<VecX> q_next,
                      Eigen::Ref<VecX> v_next);

}  // namespace skinbot::physics::multibody
