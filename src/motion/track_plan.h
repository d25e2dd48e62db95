#pragma once
/// The honest check of a plan (DESIGN.md "Checking a plan"): the planned joint angles become
/// servo targets (position servos, torque saturating at each motor's limit) driving the full
/// coupled simulation (skeleton + FEM skin + ground contact); what the simulated robot does is
/// measured against the plan's schedule. Used for every plan and for the kinematic-only baseline.
#include <functional>
#include <string>
#include <vector>

#include "core/types.h"
#include "motion/gait_plan.h"
#include "physics/coupling/coupled_model.h"
#include "physics/coupling/step_measures.h"
#include "physics/fem/fem_data.h"

namespace skinbot::motion {

struct TrackingOptions {
  double backward_slip_m = 0.005;  ///< a stance foot moving back more than this is a slip (m)
  double saturation_ratio = 0.99;  ///< |tau| >= ratio x limit counts as saturated
  int newton_iterations = 8;       ///< per step and contact round
  /// Before frame 0 the servo targets move from the rest angles to the plan's first frame in
  /// this time (s, >= 0; smoothstep), all feet down: a plan that starts mid-cycle (feet away
  /// from rest) does not begin with a jump. Not measured; 0 starts the plan from rest directly.
  double lead_in_s = 0.0;
};

/// Per frame of the simulation (frame i at plan time i dt; frame 0 is the start state).
struct TrackedFrame {
  double t_s = 0;
  VecX q;                         ///< skeleton configuration
  VecX tau_nm;                    ///< motor torques (#joints, N·m)
  Vec3 p_WCom = Vec3::Zero();     ///< skeleton + skin COM (m)
  bool has_cop = false;
  Vec2 p_WCop = Vec2::Zero();     ///< COP (m), when has_cop
  double cop_margin_m = 0;        ///< signed distance to the scheduled support polygon (+ inside)
  double normal_force_n = 0;
  int unscheduled_contacts = 0;   ///< contact vertices not on a scheduled stance foot
};

/// What the simulation did, with the figures of DESIGN.md / summary.json.
struct TrackingResult {
  std::vector<TrackedFrame> frames;
  double distance_m = 0;        ///< root displacement along the initial heading (m)
  double speed_m_s = 0;         ///< distance / duration
  double root_path_error_m = 0; ///< max |root - planned root| over the frames (m, 3D)
  VecX torque_max_nm;           ///< per joint max |tau|
  VecX saturated_fraction;      ///< per joint, share of steps at the limit
  double cop_margin_min_m = 0;  ///< min over frames with ground contact (m)
  int cop_outside_frames = 0;   ///< frames with COP outside (or no COP while scheduled to stand)
  int unscheduled_contact_frames = 0;
  int backward_slips = 0;       ///< stance intervals in which a foot slid back > backward_slip_m
  double root_roll_range_deg = 0, root_pitch_range_deg = 0;
  double step_time_median_s = 0;
  std::string failure;          ///< empty, or why the simulation stopped (frames kept so far)
};

/// Simulates `plan` from the rest state q0 of `model` (after the lead-in, options.lead_in_s)
/// with joint_targets_rad[i] (#joints) as the servo targets for frame i (i = 1 .. plan.frames -
/// 1), at the plan's time step (which must equal
/// model.timestep_s). `vertex_link` (#skin vertices) is the link each skin vertex follows
/// (DesignedRobot::skinning): a contact vertex on a foot link whose foot is in stance is
/// scheduled; any other contact is not. `planned_root_W` (#frames, optional: empty) is the plan's
/// root path. `on_frame` (optional) sees the state of every frame after it is measured (e.g. to
/// record video snapshots). Throws Error(kBadInput) on size mismatches; a failing step ends the
/// run with `failure` set and the frames so far kept.
using TrackingObserver = std::function<void(int frame, physics::coupling::CoupledData& data,
                                            const physics::coupling::StepMeasures& measures)>;
TrackingResult trackPlan(const physics::coupling::CoupledModel& model, const VecX& q0,
                         const VecXi& vertex_link, const GaitPlan& plan,
                         const std::vector<VecX>& joint_targets_rad,
                         const std::vector<Vec3>& planned_root_W,
                         const TrackingOptions& options = {},
                         const TrackingObserver& on_frame = {});

}  // namespace skinbot::motion
