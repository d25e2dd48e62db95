#include "physics/multibody/link_jacobian.h"

#include <Eigen/Geometry>
#include <string>

#include "core/error.h"
#include "physics/multibody/spatial.h"

namespace skinbot::physics::multibody {

void linkJacobian(const Model& model, const Data& data, int link, const Vec3& p_LP,
                  Eigen::Ref<MatX> J) {
  data.checkMatches(model, "linkJacobian");
  if (link < 0 || link >= model.numLinks()) {
    throwBadInput("multibody::linkJacobian: link index " + std::to_string(link) +
                  " is outside [0, " + std::to_string(model.numLinks()) + ")");
  }
  spatial::checkSize("linkJacobian", "J (rows)", J.rows(), 6);
  spatial::checkSize("linkJacobian", "J (cols)", J.cols(), model.nv());
  J.setZero();
  const Vec3 p_WP = data.p_WL[link] + data.R_WL[link] * p_LP;
  for (int k = link; k > 0; k = model.links[k].parent) {
    const Vec6& s = data.S[k];
    const int c = data.link_dof[k];
    J.block<3, 1>(0, c) = s.tail<3>() + s.head<3>().cross(p_WP);
    J.block<3, 1>(3, c) = s.head<3>();
  }
  if (model.floating_base) {
    J.block<3, 3>(0, 0).setIdentity();
    const Mat3& R = data.R_WL[0];
    const Vec3 r = p_WP - data.p_WL[0];
    for (int i = 0; i < 3; ++i) {
      J.block<3, 1>(0, 3 + i) = R.col(i).cross(r);
      J.block<3, 1>(3, 3 + i) = R.col(i);
    }
  }
}

const MatX& linkJacobian(const Model& model, Data& data, int link, const Vec3& p_LP) {
  linkJacobian(model, data, link, p_LP, data.J);
  return data.J;
}

}  // namespace skinbot::physics::multibody
