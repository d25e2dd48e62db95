#pragma once
/// Forward kinematics of the kinematic tree: link poses, joint axes, spatial inertias and
/// (optionally) spatial velocities.
#include <Eigen/Core>

#include "physics/multibody/data.h"
#include "physics/multibody/model.h"

namespace skinbot::physics::multibody {

/// Positions stage. Fills data.R_WL, p_WL, p_WCom, S, S_root and I_O from
///   q  model.nq(): [p_WR (m), quaternion of R_WR (w, x, y, z), joint angles (rad)] for a
///      floating base, the joint angles only for a fixed base (root at the world origin).
/// The quaternion is normalised before use (q itself is not changed). Link k's frame is
/// R_WL[k] = R_WL[parent] R_PJ Rot(axis_J, angle), p_WL[k] = p_WL[parent] + R_WL[parent] p_PJ.
/// Throws Error(kBadInput) on a size mismatch or a quaternion of norm < 1e-12 or not finite.
void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const VecX>& q);

/// Positions and velocities stage: as above, plus data.V (spatial velocity of every link, world
/// axes about the origin) from
///   v  model.nv(): [v_WR_W (m/s), w_WR_R (rad/s, root frame), joint rates (rad/s)]
///      (joint rates only for a fixed base).
void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                       const Eigen::Ref<const VecX>& v);

}  // namespace skinbot::physics::multibody
