#pragma once
/// Small spatial-algebra helpers shared by the multibody algorithms (inline, fixed size).
///
/// Every spatial vector in skinbot's multibody code is expressed in world axes and taken about
/// the world origin O (Plücker coordinates in the world frame, as in Featherstone's "absolute"
/// formulation), so no frame transforms are needed between links:
///   motion vector  m = [w; v_O]  w: angular velocity (rad/s); v_O: velocity of the body-fixed
///                                point that coincides with O (m/s). A point P of the body moves
///                                with v_P = v_O + w x p_WP.
///   force vector   f = [n_O; f]  n_O: moment about O (N·m); f: force (N). Power = m · f.
#include <string>

#include "core/error.h"
#include "core/types.h"

namespace skinbot::physics::multibody::spatial {

/// a x b (written out here so this header needs only <Eigen/Core>).
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return Vec3(a.y() * b.z() - a.z() * b.y(), a.z() * b.x() - a.x() * b.z(),
              a.x() * b.y() - a.y() * b.x());
}

/// Cross-product matrix: skew(a) * b = a x b.
inline Mat3 skew(const Vec3& a) {
  Mat3 S;
  S << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return S;
}

/// Motion cross product V x m (derivative of a motion vector m moving with velocity V).
inline Vec6 crossMotion(const Vec6& V, const Vec6& m) {
  const Vec3 w = V.head<3>();
  const Vec3 v = V.tail<3>();
  Vec6 out;
  out.head<3>() = cross(w, m.head<3>());
  out.tail<3>() = cross(w, m.tail<3>()) + cross(v, m.head<3>());
  return out;
}

/// Force cross product V x* f (derivative of a force vector f moving with velocity V).
inline Vec6 crossForce(const Vec6& V, const Vec6& f) {
  const Vec3 w = V.head<3>();
  const Vec3 v = V.tail<3>();
  Vec6 out;
  out.head<3>() = cross(w, f.head<3>()) + cross(v, f.tail<3>());
  out.tail<3>() = cross(w, f.tail<3>());
  return out;
}

/// Spatial inertia about O in world axes of a body with mass m (kg), centre of mass c (world, m)
/// and rotational inertia I_c about the COM in world axes (kg·m²):
///   [ I_c + m [c]x [c]x^T   m [c]x ]
///   [ m [c]x^T              m 1    ]
inline Mat6 inertiaAtOrigin(double m, const Vec3& c, const Mat3& I_c) {
  const Mat3 C = skew(c);
  Mat6 I;
  I.topLeftCorner<3, 3>() = I_c - m * C * C;
  I.topRightCorner<3, 3>() = m * C;
  I.bottomLeftCorner<3, 3>() = -m * C;
  I.bottomRightCorner<3, 3>() = m * Mat3::Identity();
  return I;
}

/// Throws Error(kBadInput) naming the function and argument when a size does not match.
inline void checkSize(const char* function, const char* argument, Eigen::Index got,
                      Eigen::Index expected) {
  if (got != expected) {
    throwBadInput(std::string("multibody::") + function + ": argument '" + argument +
                  "' has size " + std::to_string(got) + ", expected " + std::to_string(expected));
  }
}

}  // namespace skinbot::physics::multibody::spatial
