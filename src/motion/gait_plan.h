#pragma once
/// The kinematic wish of a motion, frame by frame: which feet stand, where each foot and the
/// centre of mass should be, and the heading. Gait synthesis (motion/gait_synthesis) makes it
/// from a motion spec; the space-time optimization (motion/spacetime) and the kinematic-only
/// baseline consume it. World frame W: z up, x the robot's forward direction at t = 0, the
/// ground at z = 0; metres, radians, seconds.
#include <string>
#include <vector>

#include "core/types.h"

namespace skinbot::motion {

/// One foot's schedule and targets, per frame.
struct FootPlan {
  std::string leg;     ///< e.g. "front_left" (RobotSpec::links[foot_link].leg)
  int foot_link = -1;  ///< index into RobotSpec::links: the leg's last link
  /// #frames: 1 while the foot is scheduled to stand on the ground, 0 while it swings.
  std::vector<char> stance;
  /// #frames: the wished sole centre (m, W); z = 0 in stance, the swing curve in the air.
  std::vector<Vec3> p_WSole;
};

/// The whole wish. Frame i is at time i * timestep_s, i = 0 .. frames - 1.
struct GaitPlan {
  std::string gait;          ///< the preset or "csv" (explicit targets)
  double timestep_s = 0.005; ///< (s, > 0)
  int frames = 0;            ///< >= 2
  double cycle_s = 0;        ///< one gait cycle (s); 0 for non-periodic motions
  bool periodic = false;     ///< the last frame should equal the first (joint angles)
  std::vector<FootPlan> feet;     ///< in link order
  std::vector<Vec3> p_WCom;       ///< #frames: wished centre of mass (m, W)
  std::vector<double> yaw_rad;    ///< #frames: wished heading of the torso (rad, about +z)
  /// #frames by #joints wished joint angles (rad) when the motion gives them (targets_csv,
  /// ankle_fold); empty otherwise.
  std::vector<VecX> joint_targets_rad;
  double speed_m_s = 0;       ///< forward speed asked (m/s)
  double turn_rate_rad_s = 0; ///< yaw rate asked (rad/s)
};

}  // namespace skinbot::motion
