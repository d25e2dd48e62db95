#pragma once
/// The skeleton as a kinematic tree: an immutable description (Pinocchio-style Model).
/// Per-state caches live in multibody::Data (data.h).
///
/// Generalized coordinates and velocities (same convention as MuJoCo's free joint):
///   q  (7 + n): p_WR (root origin in world, m), quaternion of R_WR (w, x, y, z), joint angles (rad)
///   v  (6 + n): v_WR_W (root origin velocity in world, m/s), w_WR_R (root angular velocity in
///               the root frame, rad/s), joint rates (rad/s)
/// A fixed-base model has no root coordinates: q and v are the n joint angles and rates.
#include <string>
#include <vector>

#include "core/types.h"

namespace skinbot::physics::multibody {

/// One rigid link with the joint that connects it to its parent.
struct Link {
  std::string name;
  int parent = -1;               ///< index of the parent link; -1 for the root link only
  std::string joint_name;        ///< name of the joint to the parent (empty for the root)
  /// Joint frame J in the parent link frame P at zero joint angle: p_PJ (m), R_PJ.
  Vec3 p_PJ = Vec3::Zero();
  Mat3 R_PJ = Mat3::Identity();
  /// Revolute joint axis, unit vector in the joint frame J (= child link frame at q = 0).
  Vec3 axis_J = Vec3::UnitZ();
  double lower_rad = -3.14159265358979;  ///< joint limit (rad), lower <= upper
  double upper_rad = 3.14159265358979;
  double damping_nms = 0.0;      ///< viscous joint damping (N·m·s/rad), >= 0
  double torque_limit_nm = 0.0;  ///< motor torque limit |tau| <= this (N·m); 0 = passive
  /// Joint speed limit |qdot| <= this (rad/s), > 0. Default: an MG995R servo's no-load speed
  /// (about 0.17 s per 60 degrees at 6 V). Written to the URDF's <limit velocity=...>.
  double velocity_limit_rps = 6.16;
  /// Inertial properties in the link frame L (the joint frame rotated by the joint angle).
  double mass_kg = 0.0;                 ///< > 0
  Vec3 p_LCom = Vec3::Zero();           ///< centre of mass in L (m)
  Mat3 I_Com_L = Mat3::Identity() * 1e-6;  ///< inertia about the COM, axes of L (kg·m²), SPD
};

struct Model {
  std::vector<Link> links;   ///< topologically ordered: parent index < child index
  bool floating_base = true;
  Vec3 gravity_W = Vec3(0.0, 0.0, -9.81);  ///< m/s², world frame (z up)

  [[nodiscard]] int numLinks() const { return static_cast<int>(links.size()); }
  /// Number of revolute joints (= links - 1).
  [[nodiscard]] int numJoints() const { return numLinks() - 1; }
  [[nodiscard]] int nq() const { return (floating_base ? 7 : 0) + numJoints(); }
  [[nodiscard]] int nv() const { return (floating_base ? 6 : 0) + numJoints(); }
  /// Index of joint j's angle within q, and of its rate within v (joint j drives link j+1).
  [[nodiscard]] int jointQIndex(int j) const { return (floating_base ? 7 : 0) + j; }
  [[nodiscard]] int jointVIndex(int j) const { return (floating_base ? 6 : 0) + j; }
  [[nodiscard]] double totalMass() const {
    double m = 0;
    for (const auto& l : links) m += l.mass_kg;
    return m;
  }
};

}  // namespace skinbot::physics::multibody
