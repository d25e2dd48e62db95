#pragma once
/// The alternation between the space-time plan of the skeleton and the skinned robot's full
/// dynamics (DESIGN.md "Alternation"; issue "Motion stage, part 2").
///
/// Round 0: space-time with the skin as static link mass and no follow term. Every later round
/// r: the skin pass gives the skin's load on every link per frame (skin_load.h) for the last
/// plan; the space-time is solved again with those loads as external link forces, its motor
/// torque constraints, the follow term on the last plan with a_f raised by follow_growth per
/// round, warm-started from the last solution. It stops when two successive plans agree within
/// joint_tol_rad on every joint angle and root_tol_m on the root position, or after max_rounds.
///
/// The skin pass: the frame-by-frame QPCC along the plan (frame_by_frame.h: condensed full
/// dynamics, motor limits, labelled contact, each frame stepped in the coupled simulation) when
/// options.frame_by_frame and sole patches are given; its stepped states give the skin loads and
/// its configurations the next follow targets. Where it stopped early (a frame's QP failed), and
/// without it, the loads come from the round's check: the coupled simulation driven the way the
/// real robot is (the plan's joint angles as servo targets, torques saturating at the motor
/// limits, FEM skin, ground contact: trackPlan), which is every round's honest check (DESIGN.md:
/// "simulate the skin with the coupling constraints to get u and lambda").
///
/// skin_model: "none" plans the skeleton alone (no skin mass, one round), "mass" the skin as
/// static mass (one round), "full" the rounds above. Every round's plan is checked in the full
/// simulation whatever the skin model.
#include <functional>
#include <string>
#include <vector>

#include "core/types.h"
#include "motion/alternation/alternation_options.h"
#include "motion/alternation/skin_load.h"
#include "motion/frame/frame_by_frame.h"
#include "motion/gait_plan.h"
#include "motion/spacetime/solve_spacetime.h"
#include "motion/track_plan.h"
#include "physics/coupling/coupled_model.h"
#include "physics/multibody/model.h"

namespace skinbot::motion {

struct AlternationRound {
  int round = 0;
  SpacetimeResult plan;
  TrackingResult check;             ///< the plan in the full simulation
  FrameByFrameResult frames;        ///< the frame-by-frame pass ("full" with frame_by_frame)
  bool has_frames = false;
  double max_joint_change_rad = 0;  ///< against the previous round's plan (round 0: 0)
  double max_root_change_m = 0;
  double follow_weight = 0;         ///< a_f used (0 in round 0)
  double max_skin_torque_nm = 0;    ///< largest |skin load torque| on a link used (N·m)
  double seconds = 0;               ///< space-time + check (s)
};

/// A motor the plan needs more of than it has: from a diagnostic space-time solve without the
/// torque constraints, run when a round's solve with them fails.
struct MotorDemand {
  int joint = -1;            ///< joint index
  double need_nm = 0;        ///< largest |tau| the unconstrained plan asks (N·m)
  double limit_nm = 0;       ///< what the constraint allowed (fraction x U, N·m)
  std::vector<int> frames;   ///< frames where the need exceeds the limit
};

struct AlternationResult {
  std::vector<AlternationRound> rounds;  ///< round 0 first; the last is the result
  bool converged = false;  ///< two successive plans agreed (always true for one-round models)
  std::string stop_reason;
  /// When a solve with the torque constraints failed: the motors whose need exceeds their limit
  /// in the same problem solved without them (empty otherwise, or when none does: then the
  /// failure is not the motors').
  std::vector<MotorDemand> motor_demand;
  bool diagnosed = false;  ///< the diagnostic solve ran
};

/// What the alternation needs from the caller besides the models.
struct AlternationInputs {
  const physics::coupling::CoupledModel* coupled = nullptr;  ///< the skinned robot
  VecX q0;                                    ///< its rest configuration
  VecXi vertex_link;                          ///< skin vertex -> link
  physics::multibody::Model bare;             ///< the skeleton alone (gravity on)
  physics::multibody::Model with_skin;        ///< the skeleton with the skin's static mass
  /// The servo targets the check drives for a plan (#frames by #joints), e.g. the servo
  /// program's speed- and range-limited angles.
  std::function<std::vector<VecX>(const SpacetimeResult&)> servo_targets;
  /// The sole patches as contact groups (the frame-by-frame pass; may be empty: no pass).
  std::vector<physics::coupling::ContactGroup> sole_groups;
  FrameByFrameOptions frame_options;
  /// Called before each round's check (round index): e.g. to reset a video record.
  std::function<void(int)> before_check;
  TrackingObserver on_check_frame;  ///< sees every frame of every check (optional)
  /// Called after every round (e.g. a checkpoint or a log line).
  std::function<void(const AlternationRound&)> after_round;
};

/// Runs the rounds. Throws Error(kBadInput) for inconsistent inputs; a space-time solve that
/// does not converge or a check that fails is recorded in its round and ends the alternation
/// (stop_reason says why), keeping the rounds so far.
AlternationResult alternate(const GaitPlan& plan, const std::vector<SpacetimeFoot>& feet,
                            const SpacetimeSolveOptions& spacetime,
                            const TrackingOptions& tracking, const AlternationOptions& options,
                            const AlternationInputs& in);

/// Largest joint-angle difference (rad) and root-position difference (m) of two plans over
/// every frame.
std::pair<double, double> planChange(const SpacetimeResult& a, const SpacetimeResult& b, int nj);

}  // namespace skinbot::motion
