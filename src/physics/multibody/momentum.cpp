#include "physics/multibody/momentum.h"

#include <Eigen/Geometry>

#include "physics/multibody/forward_kinematics.h"

namespace skinbot::physics::multibody {

Momentum momentum(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                  const Eigen::Ref<const VecX>& v) {
  forwardKinematics(model, data, q, v);
  Momentum out;
  for (int k = 0; k < model.numLinks(); ++k) {
    const Link& l = model.links[k];
    const Mat3& R = data.R_WL[k];
    const Vec3 w_W = data.V[k].head<3>();
    const Vec3 p_lin = l.mass_kg * (data.V[k].tail<3>() + w_W.cross(data.p_WCom[k]));
    out.linear_W += p_lin;
    out.angular_W += data.p_WCom[k].cross(p_lin) + R * (l.I_Com_L * (R.transpose() * w_W));
  }
  return out;
}

}  // namespace skinbot::physics::multibody
