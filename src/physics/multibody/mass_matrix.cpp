#include "physics/multibody/mass_matrix.h"

#include "physics/multibody/forward_kinematics.h"

namespace skinbot::physics::multibody {

void computeMassMatrix(const Model& model, Data& data) {
  data.checkMatches(model, "computeMassMatrix");
  const int n = model.numLinks();
  // Composite inertias: all spatial quantities are about the world origin in world axes, so a
  // subtree's inertia is the plain sum of its links' inertias.
  for (int k = 0; k < n; ++k) data.Ic[k] = data.I_O[k];
  for (int k = n - 1; k > 0; --k) data.Ic[model.links[k].parent] += data.Ic[k];

  data.M.setZero();
  for (int k = 1; k < n; ++k) {
    const int dk = data.link_dof[k];
    const Vec6 Fk = data.Ic[k] * data.S[k];
    data.M(dk, dk) = data.S[k].dot(Fk);
    for (int a = model.links[k].parent; a > 0; a = model.links[a].parent) {
      const int da = data.link_dof[a];
      data.M(da, dk) = data.M(dk, da) = data.S[a].dot(Fk);
    }
    if (model.floating_base) {
      const Vec6 col = data.S_root.transpose() * Fk;
      data.M.block<6, 1>(0, dk) = col;
      data.M.block<1, 6>(dk, 0) = col.transpose();
    }
  }
  if (model.floating_base) {
    const Mat6 IS = data.Ic[0] * data.S_root;
    data.M.topLeftCorner<6, 6>() = data.S_root.transpose() * IS;
    // Exact symmetry of the root block (the product above is symmetric up to round-off).
    const Mat6 sym =
        0.5 * (data.M.topLeftCorner<6, 6>() + data.M.topLeftCorner<6, 6>().transpose());
    data.M.topLeftCorner<6, 6>() = sym;
  }
}

const MatX& massMatrix(const Model& model, Data& data, const Eigen::Ref<const VecX>& q) {
  forwardKinematics(model, data, q);
  computeMassMatrix(model, data);
  return data.M;
}

}  // namespace skinbot::physics::multibody
