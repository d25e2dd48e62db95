#pragma once
/// Gait synthesis: from a motion spec (gait name, speed, turn rate, step height, ...) to the
/// frame-by-frame kinematic wish (footfall schedule, sole targets, COM target, heading).
/// World frame W: z up, x the robot's heading at t = 0, y to its left, ground z = 0; m, rad, s.
#include "core/types.h"
#include "design/robot_spec.h"
#include "motion/gait_plan.h"
#include "motion/motion_spec.h"

namespace skinbot::motion {

/// The plan of `spec` for `robot`. Frame i is at t_i = i * spec.timestep_s, planFrameCount(spec)
/// frames. Foot k's rest sole r_k is its leg's last link's endW() at rest projected to z = 0.
///
/// Locomotion (walk, trot, pace, bound), cycle T = spec.cycle_s, duty beta, offset phi_k: the
/// body moves rigidly by M(t): rotation by yaw(t) = turn_rate * t about the turning centre
/// c0 + (0, speed / turn_rate), or the translation speed * t along x when turn_rate = 0, where
/// c0 is the rest COM's ground projection (so the COM travels at speed along the heading). Foot k
/// stands while frac(t / T - phi_k) < beta; its j-th stance (j = floor(t / T - phi_k)) holds it
/// exactly at P_j = M((j + phi_k + beta / 2) T) r_k, i.e. under its rest position at
/// mid-stance; each swing goes from P_j to P_(j+1) = M(T) P_j (stride_m ahead along the arc)
/// as M(T g(u)) P_j with height step_height_m h(u) (the swing curve, see MotionSpec). The
/// COM target is M(t) c0 at height com_height_m (default
/// restCom(robot).z()) plus a lateral sway: sway_m times the unit first harmonic of the
/// footfall's lateral support side over a cycle (towards the stance side; 0 for trot and
/// bound, whose swings are laterally balanced).
///
/// stand, "csv": all feet stand at r_k, COM at its rest projection, heading 0.
/// lift_single / lift_double (duration D): all feet stand except the lifted ones, which swing
/// straight up to step_height_m and back (swing curve heights) during (0.3 D, 0.7 D); the COM
/// moves smoothly to the centroid of the remaining stance soles during [0, 0.3 D] (inside
/// their support polygon: for two feet the midpoint of their soles) and back during
/// [0.7 D, D].
/// ankle_fold (duration D): all feet stand (the motion is a joint-space test of the skin's
/// resistance); joint_targets_rad drive the front-left ankle (joint kind "ankle", else the
/// front-left foot link's joint) A sin(2 pi t / D): up to +min(70 deg, upper limit) at D / 4
/// and down to -min(70 deg, -lower limit) at 3 D / 4, back to 0 at D; other joints 0.
/// targets_csv: joint_targets_rad = spec.targets_rad.
///
/// Throws Error(kBadInput) naming spec.source and the key when the robot does not fit the spec:
/// a leg that is not front/rear left/right with a footfall pattern, lifted feet or
/// ankle_fold; a missing leg; targets that do not match the frames or the robot's joints.
GaitPlan synthesizeGait(const MotionSpec& spec, const design::RobotSpec& robot);

/// The robot's rest centre of mass (m, W): the skeleton links' masses (printed parts, motors,
/// payload) plus the skin estimate (skin_mass_estimate_kg) at the body surface's area centroid
/// when the body mesh is loaded.
Vec3 restCom(const design::RobotSpec& robot);

/// Swing curve `curve` ("cycloid" | "sine" | "bezier") at progress u in [0, 1]:
/// returns (g, h): g the horizontal fraction of the stride (0 -> 1), h the height as a
/// fraction of the step height (0 at both ends, 1 at u = 1/2). Formulas in MotionSpec.
Vec2 swingCurve(const std::string& curve, double u);

}  // namespace skinbot::motion
