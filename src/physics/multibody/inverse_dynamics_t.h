#pragma once
/// Scalar-templated kinematics and inverse dynamics of a floating-base Model, for exact
/// derivatives: instantiated (in inverse_dynamics_t.cpp only) for double and for the
/// automatic-differentiation scalar AdScalar (physics/multibody/autodiff_scalar.h).
///
/// Same conventions and results as inverseDynamics (inverse_dynamics.h), but the root
/// orientation is given as a rotation matrix R_WR (so callers can use any parametrization) and
/// the algorithm is a Newton-Euler recursion about each link's COM in world axes:
///   tau = M(q) a + h(q, v) - sum_k J_k^T w_k
/// with tau[0..2] the net force (N, world axes), tau[3..5] the net moment about the root origin
/// (N·m, root-frame axes) and tau[6..] the joint torques (N·m).
#include <Eigen/Core>
#include <vector>

#include "core/types.h"
#include "physics/multibody/model.h"

namespace skinbot::physics::multibody {

template <class T>
using Vec3T = Eigen::Matrix<T, 3, 1>;
template <class T>
using Mat3T = Eigen::Matrix<T, 3, 3>;
template <class T>
using VecXT = Eigen::Matrix<T, Eigen::Dynamic, 1>;

/// An external wrench on one link: force through the link-fixed point p_LP plus a pure torque.
template <class T>
struct LinkWrenchT {
  int link = 0;                          ///< index into model.links
  Vec3 p_LP = Vec3::Zero();              ///< point of application in the link frame L (m)
  Vec3T<T> force_W = Vec3T<T>::Zero();   ///< force (N), world axes
  Vec3T<T> torque_W = Vec3T<T>::Zero();  ///< pure torque (N·m), world axes
};

/// Per-link caches of the templated algorithms (sized by the constructor; n = numLinks).
template <class T>
struct KinematicsT {
  explicit KinematicsT(const Model& model);
  std::vector<Mat3T<T>> R_WL;    ///< n: link orientations
  std::vector<Vec3T<T>> p_WL;    ///< n: link frame origins (m, world)
  std::vector<Vec3T<T>> p_WCom;  ///< n: link centres of mass (m, world)
  std::vector<Vec3T<T>> a_W;     ///< n: joint axes in world (entry 0 unused)
  // Inverse-dynamics workspaces (world axes).
  std::vector<Vec3T<T>> w, alpha, acc_origin, force, moment_O;
};

/// Forward kinematics of the link frames and COMs (fills R_WL, p_WL, p_WCom, a_W).
///   p_WR   root origin (m, world)
///   R_WR   root orientation (orthonormal)
///   theta  numJoints() joint angles (rad)
template <class T>
void forwardPosesT(const Model& model, const Vec3T<T>& p_WR, const Mat3T<T>& R_WR,
                   const VecXT<T>& theta, KinematicsT<T>& kin);

/// Whole-robot centre of mass (m, world) from kin.p_WCom (forwardPosesT must have run).
template <class T>
Vec3T<T> centerOfMassT(const Model& model, const KinematicsT<T>& kin);

/// Inverse dynamics (see the file comment). Runs forwardPosesT. Throws Error(kBadInput) for a
/// fixed-base model or sizes that do not match.
///   v      nv: [v_WR_W (m/s, world), w_WR_R (rad/s, root frame), joint rates]
///   a      nv: [d/dt v_WR_W, d/dt w_WR_R, joint accelerations]
///   f_ext  any number of link wrenches (several may act on one link)
///   tau    nv output
template <class T>
void inverseDynamicsT(const Model& model, const Vec3T<T>& p_WR, const Mat3T<T>& R_WR,
                      const VecXT<T>& theta, const VecXT<T>& v, const VecXT<T>& a,
                      const std::vector<LinkWrenchT<T>>& f_ext, KinematicsT<T>& kin, VecXT<T>& tau);

/// Rotation matrix exp([r]x) of a rotation vector r (rad), smooth through r = 0 (series for
/// small angles, so derivatives at r = 0 are exact).
template <class T>
Mat3T<T> rotationFromVectorT(const Vec3T<T>& r);

}  // namespace skinbot::physics::multibody
