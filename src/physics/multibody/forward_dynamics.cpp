#include "physics/multibody/forward_dynamics.h"

#include "physics/multibody/bias_forces.h"
#include "physics/multibody/forward_kinematics.h"
#include "physics/multibody/mass_matrix.h"
#include "physics/multibody/spatial.h"
#include "physics/multibody/tree_ldlt.h"

namespace skinbot::physics::multibody {

const VecX& forwardDynamics(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                            const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& tau,
                            std::span<const LinkWrench> f_ext) {
  spatial::checkSize("forwardDynamics", "tau", tau.size(), model.nv());
  forwardKinematics(model, data, q, v);
  computeBiasForces(model, data);
  computeMassMatrix(model, data);
  computeGeneralizedExternalForces(model, data, f_ext, data.tau_ext);
  data.M_factor = data.M;
  factorTreeLdlt(data.dof_parent, data.M_factor);
  data.ddq = tau + data.tau_ext - data.h;
  solveTreeLdlt(data.dof_parent, data.M_factor, data.ddq);
  return data.ddq;
}

}  // namespace skinbot::physics::multibody
