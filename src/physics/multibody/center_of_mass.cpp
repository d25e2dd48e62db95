#include "physics/multibody/center_of_mass.h"

#include <Eigen/Geometry>

#include "physics/multibody/forward_kinematics.h"

namespace skinbot::physics::multibody {
namespace {

// Subtree masses and mass-weighted COM sums, leaves to root.
void accumulateSubtrees(const Model& model, Data& data) {
  const int n = model.numLinks();
  for (int k = 0; k < n; ++k) {
    data.subtree_mass[k] = model.links[k].mass_kg;
    data.subtree_mc[k] = model.links[k].mass_kg * data.p_WCom[k];
  }
  for (int k = n - 1; k > 0; --k) {
    const int p = model.links[k].parent;
    data.subtree_mass[p] += data.subtree_mass[k];
    data.subtree_mc[p] += data.subtree_mc[k];
  }
  data.com = data.subtree_mc[0] / data.subtree_mass[0];
}

}  // namespace

const Vec3& centerOfMass(const Model& model, Data& data, const Eigen::Ref<const VecX>& q) {
  forwardKinematics(model, data, q);
  accumulateSubtrees(model, data);
  return data.com;
}

const MatX& comJacobian(const Model& model, Data& data, const Eigen::Ref<const VecX>& q) {
  forwardKinematics(model, data, q);
  accumulateSubtrees(model, data);
  const double m_total = data.subtree_mass[0];
  // A dof moves its whole subtree rigidly: column = (m_sub / m) (s_v + s_w x c_sub).
  for (int k = 1; k < model.numLinks(); ++k) {
    const Vec6& s = data.S[k];
    const Vec3 c_sub = data.subtree_mc[k] / data.subtree_mass[k];
    data.Jcom.col(data.link_dof[k]) =
        (data.subtree_mass[k] / m_total) * (s.tail<3>() + s.head<3>().cross(c_sub));
  }
  if (model.floating_base) {
    data.Jcom.leftCols<3>().setIdentity();
    const Vec3 r = data.com - data.p_WL[0];
    for (int i = 0; i < 3; ++i) data.Jcom.col(3 + i) = data.R_WL[0].col(i).cross(r);
  }
  return data.Jcom;
}

}  // namespace skinbot::physics::multibody
