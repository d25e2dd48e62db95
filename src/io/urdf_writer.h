#pragma once
/// URDF export of the skeleton (multibody::Model).
#include <string>

#include "physics/multibody/model.h"

namespace skinbot::io {

/// URDF text of `model` for independent tools (MuJoCo, Pinocchio, ROS, Bullet).
///  - one <link> per link with <inertial>: origin xyz = p_LCom, rpy = 0, mass, and the inertia
///    about the COM in link axes (ixx ixy ixz iyy iyz izz, kg·m²);
///  - one revolute <joint> per non-root link: origin xyz = p_PJ, rpy = R_PJ as roll-pitch-yaw
///    (R = Rz(yaw) Ry(pitch) Rx(roll), extracted so that it reproduces R_PJ to round-off, also
///    at pitch = +-pi/2), axis = axis_J, limit lower/upper (rad), effort = torque_limit_nm
///    (1e-6 N·m for a passive joint, as URDF needs a positive effort), velocity =
///    velocity_limit_rps, dynamics damping = damping_nms;
///  - the root link has no parent joint. A floating base is thus left to the loader, which adds
///    the free joint (a comment in the file records model.floating_base); a fixed-base model's
///    root is the world-fixed base link, which is how loaders treat a parentless root by default.
/// Names are sanitised to [A-Za-z0-9_] (other characters become '_'; an empty link name becomes
/// "link<k>", an empty joint name "<child link>_joint", a leading digit gets a '_' prefix).
/// Numbers are printed with %.17g so they round-trip exactly.
/// Throws Error(kBadInput) naming the link when the model is invalid (validateModel) or when
/// two links or two joints share a sanitised name.
std::string toUrdf(const physics::multibody::Model& model, const std::string& robot_name);

}  // namespace skinbot::io
