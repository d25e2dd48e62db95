#pragma once
/// Forward dynamics: accelerations from forces, M(q) a = tau + sum_k J_k^T w_k - h(q, v).
#include <Eigen/Core>
#include <span>

#include "physics/multibody/data.h"
#include "physics/multibody/external_forces.h"
#include "physics/multibody/model.h"

namespace skinbot::physics::multibody {

/// Generalized acceleration a (nv, units as inverseDynamics' a) solving
///   M(q) a = tau + sum_k J_k^T w_k - h(q, v)
/// with the mass matrix by CRBA, h by RNEA and a tree L^T D L factorization of M (tree_ldlt.h).
/// Joint damping is not applied here (semiImplicitStep treats it implicitly). Runs
/// forwardKinematics(q, v); writes data.M, data.h, data.tau_ext, data.M_factor, data.ddq and
/// returns data.ddq.
///   q    model.nq() configuration,  v  model.nv() generalized velocity
///   tau  model.nv() applied generalized forces (N for root translations in world axes, N·m for
///        root rotations in root axes and for the joints)
///   f_ext  one LinkWrench per link, or empty for none
const VecX& forwardDynamics(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                            const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& tau,
                            std::span<const LinkWrench> f_ext = {});

}  // namespace skinbot::physics::multibody
