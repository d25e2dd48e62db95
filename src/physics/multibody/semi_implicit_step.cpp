#include "physics/multibody/semi_implicit_step.h"

#include <cmath>
#include <string>

#include "core/error.h"
#include "physics/multibody/bias_forces.h"
#include "physics/multibody/forward_kinematics.h"
#include "physics/multibody/integrate.h"
#include "physics/multibody/mass_matrix.h"
#include "physics/multibody/spatial.h"
#include "physics/multibody/tree_ldlt.h"

namespace skinbot::physics::multibody {

void semiImplicitStep(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                      const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& tau,
                      double dt_s, std::span<const LinkWrench> f_ext, Eigen::Ref<VecX> q_next,
                      Eigen::Ref<VecX> v_next) {
  if (!(dt_s > 0) || !std::isfinite(dt_s)) {
    throwBadInput("multibody::semiImplicitStep: dt_s must be positive and finite, got " +
                  std::to_string(dt_s));
  }
  spatial::checkSize("semiImplicitStep", "tau", tau.size(), model.nv());
  spatial::checkSize("semiImplicitStep", "q_next", q_next.size(), model.nq());
  spatial::checkSize("semiImplicitStep", "v_next", v_next.size(), model.nv());
  // Stage 1: everything at the start of the step.
  forwardKinematics(model, data, q, v);
  computeBiasForces(model, data);
  computeMassMatrix(model, data);
  computeGeneralizedExternalForces(model, data, f_ext, data.tau_ext);
  // Stage 2: velocity update with implicit damping.
  data.rhs = tau + data.tau_ext - data.h - data.damping.cwiseProduct(v);
  data.M_factor = data.M;
  data.M_factor.diagonal() += dt_s * data.damping;
  factorTreeLdlt(data.dof_parent, data.M_factor);
  solveTreeLdlt(data.dof_parent, data.M_factor, data.rhs);
  if (!data.rhs.allFinite()) {
    throwNumerical(
        "multibody::semiImplicitStep: the velocity update is not finite (check the "
        "state, forces and time step dt_s = " +
        std::to_string(dt_s) + ")");
  }
  v_next = v + dt_s * data.rhs;
  // Stage 3: position update on the manifold with the new velocity.
  data.dv = dt_s * v_next;
  integrate(model, q, data.dv, q_next);
}

}  // namespace skinbot::physics::multibody
