#pragma once
/// The skinned robot as one simulation model: the rigid skeleton (multibody::Model), the
/// neo-Hookean skin (fem::FemModel, without fixed vertices), the glue vertices attaching the
/// skin to links, the ground contact and the actuation. Immutable; per-step state and
/// workspaces are in CoupledData (coupled_data.h).
#include <utility>
#include <vector>

#include "core/types.h"
#include "physics/coupling/skin_collision.h"
#include "physics/fem/fem_model.h"
#include "physics/multibody/model.h"

namespace skinbot::physics::coupling {

/// A skin vertex glued to a point fixed in a link: C = R_WL(q) p_LP + p_WL(q) - x_v = 0.
struct GlueVertex {
  int vertex = -1;           ///< skin vertex index
  int link = -1;             ///< skeleton link index
  Vec3 p_LP = Vec3::Zero();  ///< attachment point in the link frame L (m)
};

/// Ground contact of skin vertices with the plane z = ground_z_m (normal +z), Coulomb
/// friction, solved per step as a complementarity problem by active sets (stick / slide /
/// break), as the seed paper does.
struct ContactSettings {
  bool enabled = true;
  double ground_z_m = 0.0;
  double friction_mu = 0.8;  ///< Coulomb coefficient, >= 0
  int max_rounds = 10;       ///< active-set rounds per step, >= 1
  /// Skin vertices that may touch the ground (e.g. the sole vertices); empty = all vertices.
  std::vector<int> candidates;
  double penetration_tolerance_m = 1e-5;  ///< a free vertex deeper than this is activated
};

/// How each joint is driven during a step.
enum class JointDrive {
  kTorque,   ///< tau given (clamped to the motor limit when saturate is set)
  kServo,    ///< PD to a target angle, tau = kp (q_t - q+) - kd qdot+ (implicit), saturated
  kImposed,  ///< angle imposed at the end of the step (inverse-dynamics tracking); tau read
             ///< back and, if it exceeds the limit, the joint falls back to the saturated torque
};

struct ServoGains {
  double kp_nm_per_rad = 20.0;  ///< > 0
  double kd_nms_per_rad = 0.3;  ///< >= 0
};

struct CoupledModel {
  multibody::Model skeleton;
  fem::FemModel skin;            ///< no fixed vertices: the glue moves them
  std::vector<GlueVertex> glue;  ///< distinct skin vertices
  ContactSettings contact;
  ServoGains servo;
  /// Skin-bracing capsules and skin self-collision by penalty forces (skin_collision.h);
  /// default: none.
  SkinCollisionSettings collision;
  bool saturate_torques = true;  ///< |tau_j| <= links[j+1].torque_limit_nm where that is > 0
  double timestep_s = 0.005;
};

/// Checks indices, distinctness and sizes; throws Error(kBadInput) naming the entry at fault.
void validateCoupledModel(const CoupledModel& model);

}  // namespace skinbot::physics::coupling

namespace skinbot::physics::coupling {

/// Glue vertices for skin vertices given in world coordinates at configuration q0: each
/// (vertex, link) pair gets p_LP = R_WL(q0)^T (x_vertex - p_WL(q0)).
///   vertex_link  (skin vertex, link index) pairs;  skin_rest  #V by 3 positions at q0 (m)
std::vector<GlueVertex> glueAtConfiguration(const multibody::Model& skeleton, const VecX& q0,
                                            const MatX3& skin_rest,
                                            const std::vector<std::pair<int, int>>& vertex_link);

}  // namespace skinbot::physics::coupling
