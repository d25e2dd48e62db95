#include "physics/multibody/external_forces.h"

#include <Eigen/Geometry>
#include <string>

#include "core/error.h"
#include "physics/multibody/spatial.h"

namespace skinbot::physics::multibody {

Vec6 spatialForceAtOrigin(const Data& data, int link, const LinkWrench& w) {
  const Vec3 p_WP = data.p_WL[link] + data.R_WL[link] * w.p_LP;
  Vec6 f;
  f.head<3>() = w.torque_W + p_WP.cross(w.force_W);
  f.tail<3>() = w.force_W;
  return f;
}

void checkWrenchCount(const Model& model, std::span<const LinkWrench> f_ext, const char* function) {
  if (!f_ext.empty() && static_cast<int>(f_ext.size()) != model.numLinks()) {
    throwBadInput(std::string("multibody::") + function + ": f_ext has " +
                  std::to_string(f_ext.size()) + " wrenches, expected none or one per link (" +
                  std::to_string(model.numLinks()) + ")");
  }
}

void computeGeneralizedExternalForces(const Model& model, Data& data,
                                      std::span<const LinkWrench> f_ext, Eigen::Ref<VecX> tau_out) {
  data.checkMatches(model, "computeGeneralizedExternalForces");
  checkWrenchCount(model, f_ext, "computeGeneralizedExternalForces");
  spatial::checkSize("computeGeneralizedExternalForces", "tau_out", tau_out.size(), model.nv());
  tau_out.setZero();
  if (f_ext.empty()) return;
  const int n = model.numLinks();
  for (int k = 0; k < n; ++k) data.F[k] = spatialForceAtOrigin(data, k, f_ext[k]);
  // Each joint sees the wrenches of its subtree: accumulate leaves to root.
  for (int k = n - 1; k > 0; --k) {
    tau_out(data.link_dof[k]) = data.S[k].dot(data.F[k]);
    data.F[model.links[k].parent] += data.F[k];
  }
  if (model.floating_base) tau_out.head<6>() = data.S_root.transpose() * data.F[0];
}

}  // namespace skinbot::physics::multibody
