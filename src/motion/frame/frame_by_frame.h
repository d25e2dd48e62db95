#pragma once
/// The frame-by-frame pass (DESIGN.md "Frame-by-frame optimization"): for each frame of a plan,
/// condense the coupled step at the current state (physics::coupling::condenseFrame, one force
/// variable per sole patch), solve the frame's QPCC (frame_qpcc.h) towards the plan's next
/// frame, then advance the full coupled simulation one torque-driven step with the QP's torques
/// (every joint kTorque, full ground contact), so the next frame starts from the physically
/// stepped state. Records per frame what the QP predicted next to what the step did.
#include <functional>
#include <string>
#include <vector>

#include "core/types.h"
#include "motion/frame/frame_qpcc.h"
#include "motion/gait_plan.h"
#include "physics/coupling/condense_frame.h"
#include "physics/coupling/coupled_data.h"
#include "physics/coupling/coupled_model.h"

namespace skinbot::motion {

struct FrameByFrameOptions {
  FrameQpccOptions qpcc;
  int newton_iterations = 8;  ///< per coupled step and contact round (>= 1)
  /// A patch of a foot scheduled to stand is a stance patch (fixed in round 0) when its lowest
  /// vertex is within this of the ground at the frame start (m, >= 0); a scheduled patch still
  /// in the air is left free (its force 0) until it gets there.
  double touch_tolerance_m = 0.002;
  VecX tau_initial;  ///< nj torques before frame 0 (N·m) for the torque smoothness; empty = 0
  /// Called after every step with the index of the frame reached (i + 1) and the stepped
  /// state (e.g. to read the skin's loads for the alternation); optional.
  std::function<void(int, physics::coupling::CoupledData&)> on_step;
};

/// One frame i -> i + 1.
struct FrameRecord {
  int frame = 0;                       ///< i: the QP and the step go from frame i to frame i + 1
  double t_s = 0;                      ///< time of frame i + 1 (s)
  VecX q;                              ///< nq configuration after the step (frame i + 1)
  VecX tau_nm;                         ///< nj torques of the QP, applied by the step (N·m)
  std::vector<Vec3> qp_patch_force;    ///< #patches QP ground force on the skin (N, W)
  std::vector<Vec3> step_patch_force;  ///< #patches the step's, summed over the patch vertices
  double force_diff_max_n = 0;         ///< max over patches |qp - step| (N)
  double total_force_diff_n = 0;       ///< |sum qp - sum step| over all patches (N)
  double qp_normal_force_n = 0, step_normal_force_n = 0;  ///< total, patches only (N)
  bool has_cop = false;                                   ///< QP normal force > 0
  Vec2 cop = Vec2::Zero();  ///< QP COP (m, W xy; patch positions at the frame start)
  double cop_margin_m = 0;  ///< of the QP COP in the scheduled polygon (m, + inside)
  bool step_has_cop = false;
  Vec2 step_cop = Vec2::Zero();        ///< COP of the step's contact forces after the step (m)
  double step_cop_margin_m = 0;        ///< in the same polygon (m)
  std::vector<Vec2> support_polygon;   ///< scheduled: hull of the stance patches' vertices (m)
  int step_stick = 0, step_slide = 0;  ///< the step's sticking / sliding contact vertices
  int step_saturated = 0;              ///< joints the step clamped to their motor limit
  std::string labels;  ///< one letter per patch (patchLabelLetter) of the accepted QP
  int rounds = 0;
  std::vector<QpccRound> round_log;  ///< per round: labels, QP status, objective, time
  bool converged = false;
  double slack_total = 0;  ///< COP slack (m·N)
  double objective = 0;
  // Times (s): the condensation (assembly, factorization, solve, its total), the QP rounds, the
  // frame's optimization (condensation + QP) and the coupled step that follows.
  double assembly_s = 0, factorization_s = 0, solve_s = 0, condense_s = 0, qp_s = 0, frame_s = 0,
         step_s = 0;
};

struct FrameByFrameResult {
  std::vector<FrameRecord> frames;  ///< the frames done
  std::string failure;  ///< empty, or "frame i: ..." (QP status and message, or the step's error)
  int failed_frame = -1;
  QpStatus failed_status = QpStatus::kOptimal;  ///< of the failed frame's QP (if the QP failed)
  VecX torque_max_nm;                           ///< nj max |tau| over the frames (N·m)
  double force_diff_max_n = 0;                  ///< max of FrameRecord::force_diff_max_n
  double cop_margin_min_m = 0;  ///< min QP COP margin over frames with a COP and a polygon
  // Medians over the frames (s).
  double median_frame_s = 0, median_assembly_s = 0, median_factorization_s = 0, median_solve_s = 0,
         median_condense_s = 0, median_qp_s = 0, median_step_s = 0;
};

/// Runs the frame-by-frame pass over `plan` from the rest state q0 of `model`.
///   groups       the sole patches as contact groups (design::soleContactGroups; not glued)
///   vertex_link  #skin vertices: the link each vertex follows (DesignedRobot::skinning); a
///                group belongs to the plan foot whose foot_link its first vertex follows
///   plan         stance schedule per foot (frames, timestep_s = model.timestep_s)
///   qbar         plan.frames x nq: the space-time plan's configurations (follow targets)
/// The flatness targets are the patches' height offsets within their foot at q0. Throws
/// Error(kBadInput) on inconsistent inputs; a frame whose QP fails (status not optimal) or
/// whose step throws ends the pass with `failure` set and the frames so far kept.
FrameByFrameResult runFrameByFrame(const physics::coupling::CoupledModel& model, const VecX& q0,
                                   const VecXi& vertex_link,
                                   const std::vector<physics::coupling::ContactGroup>& groups,
                                   const GaitPlan& plan, const std::vector<VecX>& qbar,
                                   const FrameByFrameOptions& options = {});

}  // namespace skinbot::motion
