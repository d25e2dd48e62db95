#include "physics/multibody/data.h"

#include <string>

#include "core/error.h"
#include "physics/multibody/validate_model.h"

namespace skinbot::physics::multibody {

Data::Data(const Model& model) {
  validateModel(model);
  num_links = model.numLinks();
  nq = model.nq();
  nv = model.nv();
  const int n = num_links;

  link_dof.assign(n, -1);
  dof_parent.assign(nv, -1);
  damping = VecX::Zero(nv);
  const int root_dofs = model.floating_base ? 6 : 0;
  for (int d = 1; d < root_dofs; ++d) dof_parent[d] = d - 1;
  for (int k = 1; k < n; ++k) {
    const int dof = model.jointVIndex(k - 1);
    link_dof[k] = dof;
    const int parent = model.links[k].parent;
    dof_parent[dof] = parent == 0 ? root_dofs - 1 : link_dof[parent];
    damping(dof) = model.links[k].damping_nms;
  }

  R_WL.assign(n, Mat3::Identity());
  p_WL.assign(n, Vec3::Zero());
  p_WCom.assign(n, Vec3::Zero());
  S.assign(n, Vec6::Zero());
  I_O.assign(n, Mat6::Zero());
  V.assign(n, Vec6::Zero());
  A.assign(n, Vec6::Zero());
  F.assign(n, Vec6::Zero());
  Ic.assign(n, Mat6::Zero());
  M = MatX::Zero(nv, nv);
  h = VecX::Zero(nv);
  tau = VecX::Zero(nv);
  tau_ext = VecX::Zero(nv);
  ddq = VecX::Zero(nv);
  rhs = VecX::Zero(nv);
  dv = VecX::Zero(nv);
  M_factor = MatX::Zero(nv, nv);
  total_mass = model.totalMass();
  Jcom = MatX::Zero(3, nv);
  subtree_mass.assign(n, 0.0);
  subtree_mc.assign(n, Vec3::Zero());
  J = MatX::Zero(6, nv);
}

void Data::checkMatches(const Model& model, const char* function) const {
  if (model.numLinks() != num_links || model.nv() != nv || model.nq() != nq) {
    throwBadInput(std::string("multibody::") + function + ": Data was built for a model with " +
                  std::to_string(num_links) + " links and nv = " + std::to_string(nv) +
                  ", the model given has " + std::to_string(model.numLinks()) +
                  " links and nv = " + std::to_string(model.nv()));
  }
}

}  // namespace skinbot::physics::multibody
