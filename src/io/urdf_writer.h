#pragma once
/// URDF export of the skeleton (multibody::Model).
#include <string>
#include <vector>

#include "core/types.h"
#include "physics/multibody/model.h"

namespace skinbot::io {

/// A visual mesh of a link: an STL file in metres, in the link frame L of the model (origin at
/// the joint, axes as the model's link axes).
struct UrdfMesh {
  std::string filename;  ///< relative to the URDF file, e.g. "meshes/torso.stl"
  std::string material;  ///< a name from UrdfGeometry::materials
};

/// A collision box of a link: centre p_LB (m) and axes R_LB (columns) in the link frame,
/// edge lengths size_m (m, each > 0) along those axes.
struct UrdfBox {
  Vec3 p_LB = Vec3::Zero();
  Mat3 R_LB = Mat3::Identity();
  Vec3 size_m = Vec3::Zero();
};

struct UrdfMaterial {
  std::string name;
  Vec3 rgb = Vec3::Constant(0.8);  ///< linear colour in [0, 1] (opaque)
};

/// The geometry of every link (optional in toUrdf).
struct UrdfGeometry {
  std::vector<std::vector<UrdfMesh>> visuals;    ///< #links (empty: no visuals)
  std::vector<std::vector<UrdfBox>> collisions;  ///< #links (empty: no collisions)
  std::vector<UrdfMaterial> materials;
  /// The folder of the meshes relative to the URDF (e.g. "meshes"): written as the MuJoCo
  /// extension <mujoco><compiler discardvisual="false" fusestatic="false" meshdir="..."/>
  /// </mujoco>, since MuJoCo's URDF import otherwise drops visuals, reads mesh files by their
  /// bare name next to the URDF and fuses the jointless root into the world. Empty: none.
  std::string mujoco_meshdir;
};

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
///  - with `geometry`: per link one <visual> per mesh (origin = identity: the STL is in the
///    link frame; <material> by name, declared once at the top with its rgba) and one
///    <collision> <box> per collision box (origin xyz = p_LB, rpy of R_LB), then the MuJoCo
///    extension when mujoco_meshdir is set.
/// Names are sanitised to [A-Za-z0-9_] (other characters become '_'; an empty link name becomes
/// "link<k>", an empty joint name "<child link>_joint", a leading digit gets a '_' prefix).
/// Numbers are printed with %.17g so they round-trip exactly.
/// Throws Error(kBadInput) naming the link when the model is invalid (validateModel) or when
/// two links or two joints share a sanitised name; naming the link and the field when the
/// geometry does not match the model (visuals or collisions not one list per link, a box with
/// an edge <= 0, an empty file name, a material not declared).
std::string toUrdf(const physics::multibody::Model& model, const std::string& robot_name,
                   const UrdfGeometry& geometry = {});

}  // namespace skinbot::io
