#include "physics/multibody/integrate.h"

#include <Eigen/Geometry>
#include <cmath>

#include "physics/multibody/spatial.h"

namespace skinbot::physics::multibody {
namespace {

// Unit quaternion exp(theta / 2) of a rotation vector theta (rad).
Eigen::Quaterniond quatExp(const Vec3& theta) {
  const double angle = theta.norm();
  const double half = 0.5 * angle;
  // sin(half) / angle, with its Taylor series near 0.
  const double s = angle < 1e-8 ? 0.5 - angle * angle / 48.0 : std::sin(half) / angle;
  return Eigen::Quaterniond(std::cos(half), s * theta.x(), s * theta.y(), s * theta.z());
}

// Rotation vector of a unit quaternion (angle in [0, pi]).
Vec3 quatLog(Eigen::Quaterniond quat) {
  if (quat.w() < 0) quat.coeffs() = -quat.coeffs();
  const Vec3 xyz = quat.vec();
  const double s = xyz.norm();
  if (s < 1e-12) return 2.0 * xyz / quat.w();  // angle ~ 2 s / w to first order
  return (2.0 * std::atan2(s, quat.w()) / s) * xyz;
}

}  // namespace

void integrate(const Model& model, const Eigen::Ref<const VecX>& q,
               const Eigen::Ref<const VecX>& dv, Eigen::Ref<VecX> q_out) {
  spatial::checkSize("integrate", "q", q.size(), model.nq());
  spatial::checkSize("integrate", "dv", dv.size(), model.nv());
  spatial::checkSize("integrate", "q_out", q_out.size(), model.nq());
  const int nj = model.numJoints();
  if (model.floating_base) {
    Eigen::Quaterniond quat(q(3), q(4), q(5), q(6));
    quat.normalize();
    Eigen::Quaterniond next = quat * quatExp(dv.segment<3>(3));
    next.normalize();
    q_out.head<3>() = q.head<3>() + dv.head<3>();
    q_out(3) = next.w();
    q_out(4) = next.x();
    q_out(5) = next.y();
    q_out(6) = next.z();
    q_out.tail(nj) = q.tail(nj) + dv.tail(nj);
  } else {
    q_out = q + dv;
  }
}

void difference(const Model& model, const Eigen::Ref<const VecX>& q0,
                const Eigen::Ref<const VecX>& q1, Eigen::Ref<VecX> dv_out) {
  spatial::checkSize("difference", "q0", q0.size(), model.nq());
  spatial::checkSize("difference", "q1", q1.size(), model.nq());
  spatial::checkSize("difference", "dv_out", dv_out.size(), model.nv());
  const int nj = model.numJoints();
  if (model.floating_base) {
    Eigen::Quaterniond a(q0(3), q0(4), q0(5), q0(6));
    Eigen::Quaterniond b(q1(3), q1(4), q1(5), q1(6));
    a.normalize();
    b.normalize();
    dv_out.head<3>() = q1.head<3>() - q0.head<3>();
    dv_out.segment<3>(3) = quatLog(a.conjugate() * b);
    dv_out.tail(nj) = q1.tail(nj) - q0.tail(nj);
  } else {
    dv_out = q1 - q0;
  }
}

}  // namespace skinbot::physics::multibody
