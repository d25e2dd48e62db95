#include "physics/multibody/bias_forces.h"

#include "physics/multibody/forward_kinematics.h"
#include "physics/multibody/inverse_dynamics.h"

namespace skinbot::physics::multibody {

void computeBiasForces(const Model& model, Data& data) {
  // RNEA with zero acceleration and no external loads (an empty Ref: no allocation).
  computeRnea(model, data, Eigen::Ref<const VecX>(data.rhs.head(0)), {}, data.h);
}

const VecX& biasForces(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                       const Eigen::Ref<const VecX>& v) {
  forwardKinematics(model, data, q, v);
  computeBiasForces(model, data);
  return data.h;
}

}  // namespace skinbot::physics::multibody
