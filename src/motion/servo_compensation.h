#pragma once
/// Position-servo droop compensation. A hobby servo is a position controller with a finite
/// stiffness: modelled as tau = kp (target - q) - kd qdot (physics/coupling ServoGains), it
/// only produces a torque by lagging its target, by tau / kp. A plan that knows its joint
/// torques (the space-time's inverse dynamics with the skin's loads) can command the angle at
/// which the servo produces exactly that torque at the planned angle and rate:
///   target_j,i = theta_j,i + (tau_j,i + kd thetadot_j,i) / kp,   |tau| clamped to the motor limit.
/// The servo program and the check drive the same compensated targets; the kinematic-only
/// baseline, which knows no torques, is driven uncompensated.
#include <vector>

#include "core/types.h"

namespace skinbot::motion {

/// angles, torques: #frames by #joints (rad, N·m); limits: #joints motor torque limits (N·m,
/// 0 = passive joint: not compensated); dt the frame step (s, > 0) for the central-difference
/// rates (one-sided at the ends). kp > 0, kd >= 0.
/// Throws Error(kBadInput) on size mismatches or bad gains.
std::vector<VecX> compensateServoDroop(const std::vector<VecX>& angles,
                                       const std::vector<VecX>& torques, const VecX& limits,
                                       double kp_nm_per_rad, double kd_nms_per_rad, double dt);

}  // namespace skinbot::motion
