#include "physics/multibody/inverse_dynamics_t.h"

#include <cmath>
#include <string>

#include "core/error.h"
#include "physics/multibody/autodiff_scalar.h"

namespace skinbot::physics::multibody {
namespace {

template <class T>
Vec3T<T> crossT(const Vec3T<T>& a, const Vec3T<T>& b) {
  return Vec3T<T>(a.y() * b.z() - a.z() * b.y(), a.z() * b.x() - a.x() * b.z(),
                  a.x() * b.y() - a.y() * b.x());
}

template <class T>
Mat3T<T> skewT(const Vec3T<T>& a) {
  Mat3T<T> S;
  S << T(0.0), -a.z(), a.y(), a.z(), T(0.0), -a.x(), -a.y(), a.x(), T(0.0);
  return S;
}

/// Rotation by angle (rad) about a fixed unit axis (Rodrigues).
template <class T>
Mat3T<T> axisRotation(const Vec3& axis, const T& angle) {
  using std::cos;
  using std::sin;
  const Mat3 K =
      (Mat3() << 0.0, -axis.z(), axis.y(), axis.z(), 0.0, -axis.x(), -axis.y(), axis.x(), 0.0)
          .finished();
  const T s = sin(angle);
  const T c = cos(angle);
  Mat3T<T> R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double aa = axis(i) * axis(j);
      R(i, j) = (i == j ? c : T(0.0)) + s * K(i, j) + (1.0 - c) * aa;
    }
  return R;
}

template <class T>
void checkInputs(const Model& model, const VecXT<T>& theta, const VecXT<T>* v, const VecXT<T>* a,
                 const KinematicsT<T>& kin) {
  if (!model.floating_base) {
    throwBadInput("multibody::inverseDynamicsT: only floating-base models are supported");
  }
  if (theta.size() != model.numJoints()) {
    throwBadInput("multibody::inverseDynamicsT: theta has size " + std::to_string(theta.size()) +
                  ", expected " + std::to_string(model.numJoints()));
  }
  if ((v && v->size() != model.nv()) || (a && a->size() != model.nv())) {
    throwBadInput("multibody::inverseDynamicsT: v and a must have size nv = " +
                  std::to_string(model.nv()));
  }
  if (static_cast<int>(kin.R_WL.size()) != model.numLinks()) {
    throwBadInput("multibody::inverseDynamicsT: the workspace was sized for another model");
  }
}

}  // namespace

template <class T>
KinematicsT<T>::KinematicsT(const Model& model) {
  const auto n = static_cast<size_t>(model.numLinks());
  R_WL.resize(n);
  for (auto* v : {&p_WL, &p_WCom, &a_W, &w, &alpha, &acc_origin, &force, &moment_O}) v->resize(n);
}

template <class T>
void forwardPosesT(const Model& model, const Vec3T<T>& p_WR, const Mat3T<T>& R_WR,
                   const VecXT<T>& theta, KinematicsT<T>& kin) {
  checkInputs<T>(model, theta, nullptr, nullptr, kin);
  kin.R_WL[0] = R_WR;
  kin.p_WL[0] = p_WR;
  for (int k = 1; k < model.numLinks(); ++k) {
    const Link& l = model.links[k];
    const Mat3T<T> R_WJ = kin.R_WL[l.parent] * l.R_PJ.cast<T>();
    kin.R_WL[k] = R_WJ * axisRotation<T>(l.axis_J, theta(k - 1));
    kin.p_WL[k] = kin.p_WL[l.parent] + kin.R_WL[l.parent] * l.p_PJ.cast<T>();
    kin.a_W[k] = R_WJ * l.axis_J.cast<T>();
  }
  for (int k = 0; k < model.numLinks(); ++k) {
    kin.p_WCom[k] = kin.p_WL[k] + kin.R_WL[k] * model.links[k].p_LCom.cast<T>();
  }
}

template <class T>
Vec3T<T> centerOfMassT(const Model& model, const KinematicsT<T>& kin) {
  Vec3T<T> mc = Vec3T<T>::Zero();
  for (int k = 0; k < model.numLinks(); ++k) mc += model.links[k].mass_kg * kin.p_WCom[k];
  return mc / model.totalMass();
}

template <class T>
void inverseDynamicsT(const Model& model, const Vec3T<T>& p_WR, const Mat3T<T>& R_WR,
                      const VecXT<T>& theta, const VecXT<T>& v, const VecXT<T>& a,
                      const std::vector<LinkWrenchT<T>>& f_ext, KinematicsT<T>& kin,
                      VecXT<T>& tau) {
  checkInputs<T>(model, theta, &v, &a, kin);
  forwardPosesT<T>(model, p_WR, R_WR, theta, kin);
  const int n = model.numLinks();
  // Step 1, forward pass: angular velocity and acceleration, link-origin acceleration (gravity
  // enters as an upward acceleration of the base).
  kin.w[0] = R_WR * v.template segment<3>(3);
  kin.alpha[0] = R_WR * a.template segment<3>(3);
  kin.acc_origin[0] = a.template head<3>() - model.gravity_W.cast<T>();
  for (int k = 1; k < n; ++k) {
    const int p = model.links[k].parent;
    const T& qd = v(5 + k);
    const T& qdd = a(5 + k);
    const Vec3T<T> r = kin.p_WL[k] - kin.p_WL[p];
    kin.w[k] = kin.w[p] + kin.a_W[k] * qd;
    kin.alpha[k] = kin.alpha[p] + kin.a_W[k] * qdd + crossT<T>(kin.w[p], kin.a_W[k]) * qd;
    kin.acc_origin[k] = kin.acc_origin[p] + crossT<T>(kin.alpha[p], r) +
                        crossT<T>(kin.w[p], crossT<T>(kin.w[p], r));
  }
  // Step 2, Newton-Euler per link: force and moment about the world origin.
  for (int k = 0; k < n; ++k) {
    const Link& l = model.links[k];
    const Vec3T<T> rc = kin.p_WCom[k] - kin.p_WL[k];
    const Vec3T<T> acc_com = kin.acc_origin[k] + crossT<T>(kin.alpha[k], rc) +
                             crossT<T>(kin.w[k], crossT<T>(kin.w[k], rc));
    const Mat3T<T> I_W = kin.R_WL[k] * l.I_Com_L.cast<T>() * kin.R_WL[k].transpose();
    kin.force[k] = l.mass_kg * acc_com;
    const Vec3T<T> n_com = I_W * kin.alpha[k] + crossT<T>(kin.w[k], Vec3T<T>(I_W * kin.w[k]));
    kin.moment_O[k] = n_com + crossT<T>(kin.p_WCom[k], kin.force[k]);
  }
  // Step 3, external wrenches are subtracted (they supply part of the rate of momentum).
  for (const LinkWrenchT<T>& e : f_ext) {
    if (e.link < 0 || e.link >= n) {
      throwBadInput("multibody::inverseDynamicsT: external wrench on link " +
                    std::to_string(e.link) + " (model has " + std::to_string(n) + " links)");
    }
    const Vec3T<T> p_WP = kin.p_WL[e.link] + kin.R_WL[e.link] * e.p_LP.template cast<T>();
    kin.force[e.link] -= e.force_W;
    kin.moment_O[e.link] -= e.torque_W + crossT<T>(p_WP, e.force_W);
  }
  // Step 4, backward pass: each joint carries its subtree's wrench.
  tau.resize(model.nv());
  for (int k = n - 1; k > 0; --k) {
    const int p = model.links[k].parent;
    tau(5 + k) = kin.a_W[k].dot(kin.moment_O[k] - crossT<T>(kin.p_WL[k], kin.force[k]));
    kin.force[p] += kin.force[k];
    kin.moment_O[p] += kin.moment_O[k];
  }
  tau.template head<3>() = kin.force[0];
  tau.template segment<3>(3) =
      R_WR.transpose() * (kin.moment_O[0] - crossT<T>(kin.p_WL[0], kin.force[0]));
}

template <class T>
Mat3T<T> rotationFromVectorT(const Vec3T<T>& r) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T t2 = r.squaredNorm();
  T A, B;  // sin(t) / t and (1 - cos(t)) / t^2, as smooth functions of t^2
  if (t2 < 1e-4) {
    A = 1.0 - t2 / 6.0 + t2 * t2 / 120.0 - t2 * t2 * t2 / 5040.0;
    B = 0.5 - t2 / 24.0 + t2 * t2 / 720.0 - t2 * t2 * t2 / 40320.0;
  } else {
    const T t = sqrt(t2);
    A = sin(t) / t;
    B = (1.0 - cos(t)) / t2;
  }
  const Mat3T<T> K = skewT<T>(r);
  return Mat3T<T>::Identity() + A * K + B * (K * K);
}

#define SKINBOT_INSTANTIATE_ID_T(T)                                                               \
  template struct KinematicsT<T>;                                                                 \
  template void forwardPosesT<T>(const Model&, const Vec3T<T>&, const Mat3T<T>&, const VecXT<T>&, \
                                 KinematicsT<T>&);                                                \
  template Vec3T<T> centerOfMassT<T>(const Model&, const KinematicsT<T>&);                        \
  template void inverseDynamicsT<T>(                                                              \
      const Model&, const Vec3T<T>&, const Mat3T<T>&, const VecXT<T>&, const VecXT<T>&,           \
      const VecXT<T>&, const std::vector<LinkWrenchT<T>>&, KinematicsT<T>&, VecXT<T>&);           \
  template Mat3T<T> rotationFromVectorT<T>(const Vec3T<T>&);

SKINBOT_INSTANTIATE_ID_T(double)
SKINBOT_INSTANTIATE_ID_T(AdScalar)

}  // namespace skinbot::physics::multibody
