#include "physics/multibody/forward_kinematics.h"

#include <Eigen/Geometry>
#include <cmath>

#include "core/error.h"
#include "physics/multibody/spatial.h"

namespace skinbot::physics::multibody {

void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const VecX>& q) {
  data.checkMatches(model, "forwardKinematics");
  spatial::checkSize("forwardKinematics", "q", q.size(), model.nq());
  const int n = model.numLinks();
  int q0 = 0;
  if (model.floating_base) {
    const Eigen::Vector4d wxyz = q.segment<4>(3);
    const double norm = wxyz.norm();
    if (!(norm >= 1e-12) || !std::isfinite(norm)) {
      throwBadInput("multibody::forwardKinematics: the root quaternion q[3..6] has norm " +
                    std::to_string(norm) + " (expected a finite, non-zero quaternion)");
    }
    const Eigen::Quaterniond quat(wxyz(0) / norm, wxyz(1) / norm, wxyz(2) / norm, wxyz(3) / norm);
    data.R_WL[0] = quat.toRotationMatrix();
    data.p_WL[0] = q.head<3>();
    q0 = 7;
    const Mat3& R = data.R_WL[0];
    const Vec3& p = data.p_WL[0];
    data.S_root.setZero();
    data.S_root.bottomLeftCorner<3, 3>().setIdentity();
    data.S_root.topRightCorner<3, 3>() = R;
    data.S_root.bottomRightCorner<3, 3>() = spatial::skew(p) * R;
  } else {
    data.R_WL[0].setIdentity();
    data.p_WL[0].setZero();
    data.S_root.setZero();
  }
  data.S[0].setZero();
  for (int k = 1; k < n; ++k) {
    const Link& l = model.links[k];
    const Mat3& R_WP = data.R_WL[l.parent];
    const Mat3 R_WJ = R_WP * l.R_PJ;
    const double angle = q(q0 + k - 1);
    data.R_WL[k] = R_WJ * Eigen::AngleAxisd(angle, l.axis_J).toRotationMatrix();
    data.p_WL[k] = data.p_WL[l.parent] + R_WP * l.p_PJ;
    const Vec3 a_W = R_WJ * l.axis_J;
    data.S[k].head<3>() = a_W;
    data.S[k].tail<3>() = data.p_WL[k].cross(a_W);
  }
  for (int k = 0; k < n; ++k) {
    const Link& l = model.links[k];
    const Mat3& R = data.R_WL[k];
    data.p_WCom[k] = data.p_WL[k] + R * l.p_LCom;
    data.I_O[k] =
        spatial::inertiaAtOrigin(l.mass_kg, data.p_WCom[k], R * l.I_Com_L * R.transpose());
  }
}

void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                       const Eigen::Ref<const VecX>& v) {
  forwardKinematics(model, data, q);
  spatial::checkSize("forwardKinematics", "v", v.size(), model.nv());
  const int n = model.numLinks();
  int v0 = 0;
  if (model.floating_base) {
    data.V[0] = data.S_root * v.head<6>();
    v0 = 6;
  } else {
    data.V[0].setZero();
  }
  for (int k = 1; k < n; ++k) {
    data.V[k] = data.V[model.links[k].parent] + data.S[k] * v(v0 + k - 1);
  }
}

}  // namespace skinbot::physics::multibody
