#include "physics/multibody/inverse_dynamics.h"

#include <Eigen/Geometry>

#include "physics/multibody/forward_kinematics.h"
#include "physics/multibody/spatial.h"

namespace skinbot::physics::multibody {

void computeRnea(const Model& model, Data& data, const Eigen::Ref<const VecX>& a,
                 std::span<const LinkWrench> f_ext, Eigen::Ref<VecX> tau_out) {
  data.checkMatches(model, "computeRnea");
  checkWrenchCount(model, f_ext, "computeRnea");
  const bool has_a = a.size() != 0;
  if (has_a) spatial::checkSize("computeRnea", "a", a.size(), model.nv());
  spatial::checkSize("computeRnea", "tau_out", tau_out.size(), model.nv());
  const int n = model.numLinks();

  // Forward pass: accelerations. Gravity enters as a fictitious acceleration -g of the base,
  // which adds the negated weight to every link's force.
  Vec6& A0 = data.A[0];
  A0.setZero();
  A0.tail<3>() = -model.gravity_W;
  if (model.floating_base) {
    // The translation columns of S_root are fixed in the world while the rotation columns move
    // with the root: dS_root/dt v_root = [0; v_WR_W x w_W].
    const Vec3 w_W = data.V[0].head<3>();
    const Vec3 v_WR_W = data.V[0].tail<3>() + w_W.cross(data.p_WL[0]);
    A0.tail<3>() += v_WR_W.cross(w_W);
    if (has_a) A0 += data.S_root * a.head<6>();
  }
  for (int k = 1; k < n; ++k) {
    const int p = model.links[k].parent;
    // The joint axis moves with link k: d/dt (s qd) = s qdd + V_k x (s qd), s qd = V_k - V_p.
    data.A[k] = data.A[p] + spatial::crossMotion(data.V[k], data.V[k] - data.V[p]);
    if (has_a) data.A[k] += data.S[k] * a(data.link_dof[k]);
  }
  // Link forces: rate of change of momentum minus external loads.
  for (int k = 0; k < n; ++k) {
    const Mat6& I = data.I_O[k];
    data.F[k] = I * data.A[k] + spatial::crossForce(data.V[k], I * data.V[k]);
    if (!f_ext.empty()) data.F[k] -= spatialForceAtOrigin(data, k, f_ext[k]);
  }
  // Backward pass: each joint transmits the force of its subtree.
  for (int k = n - 1; k > 0; --k) {
    tau_out(data.link_dof[k]) = data.S[k].dot(data.F[k]);
    data.F[model.links[k].parent] += data.F[k];
  }
  if (model.floating_base) tau_out.head<6>() = data.S_root.transpose() * data.F[0];
}

const VecX& inverseDynamics(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                            const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& a,
                            std::span<const LinkWrench> f_ext) {
  forwardKinematics(model, data, q, v);
  spatial::checkSize("inverseDynamics", "a", a.size(), model.nv());
  computeRnea(model, data, a, f_ext, data.tau);
  return data.tau;
}

}  // namespace skinbot::physics::multibody
