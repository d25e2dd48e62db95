#include "physics/multibody/energy.h"

#include <Eigen/Geometry>

#include "physics/multibody/forward_kinematics.h"

namespace skinbot::physics::multibody {

double kineticEnergy(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                     const Eigen::Ref<const VecX>& v) {
  forwardKinematics(model, data, q, v);
  double e = 0;
  for (int k = 0; k < model.numLinks(); ++k) {
    const Link& l = model.links[k];
    const Vec3 w_W = data.V[k].head<3>();
    const Vec3 v_com = data.V[k].tail<3>() + w_W.cross(data.p_WCom[k]);
    const Vec3 w_L = data.R_WL[k].transpose() * w_W;
    e += 0.5 * l.mass_kg * v_com.squaredNorm() + 0.5 * w_L.dot(l.I_Com_L * w_L);
  }
  return e;
}

double potentialEnergy(const Model& model, Data& data, const Eigen::Ref<const VecX>& q) {
  forwardKinematics(model, data, q);
  double e = 0;
  for (int k = 0; k < model.numLinks(); ++k) {
    e -= model.links[k].mass_kg * model.gravity_W.dot(data.p_WCom[k]);
  }
  return e;
}

}  // namespace skinbot::physics::multibody
