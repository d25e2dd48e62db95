#pragma once
/// One frame's QPCC (DESIGN.md "Frame-by-frame optimization", "Contact"): the QP with contact
/// complementarity on the condensed coupled dynamics (physics/coupling/condense_frame.h, the
/// per-patch overload), solved by the seed paper's labelling of the contact patches.
///
/// Variables z = [tau (nj, N·m); c (5 #patches, N); s (#edges, m·N)]: the joint torques, each
/// patch's pyramid coefficients (patch force f_k = pyramid_basis c_k, on the skin, world: four
/// tangent directions +x, +y, -x, -y and the normal +z) and one elastic slack per support-polygon
/// edge. From the condensation, the tangent step dq and each patch's end-of-step position
/// p_k+ (the weighted mean of its vertices' rows of x_sel) are affine in z.
///
/// Objective (FrameWeights a_S, a_F, a_O, a_tau, a_C; kinematic residuals are end-of-step
/// errors divided by the time step, so they read as rad/s and m/s; torques in N·m):
///   a_S   |(dq - dq_prev) / dt|^2
///   a_F   |(dq - (qbar_next (-) q)) / dt|^2        (follow the plan's next frame)
///   a_O   sum over feet and their patches |(h_k+ - mean_foot h+ - flat_offset_k) / dt|^2
///         (flat feet: the sole patches' end-of-step heights level within a foot)
///   a_tau |tau - tau_prev|^2
///   a_C   sum over supporting (scheduled-stance) patches |(p_k+,xy - p_k,xy) / dt|^2
///   + slack_weight sum s_e  (elastic COP, an exact penalty: s = 0 whenever the COP can be met)
///   + 1/2 z' T z             (Tikhonov, so H is symmetric positive definite: T diagonal, per
///                             block of z (torques, coefficients, slacks) tikhonov = 1e-6 times
///                             the block's mean diagonal of the objective's Hessian (for the
///                             slacks, which have none: 1e-6 x slack_weight), at least
///                             tikhonov_floor = 1e-12)
/// The QP is solved Jacobi-scaled (unit diagonal of H): torque and force columns differ by
/// orders of magnitude.
/// Hard constraints: |tau_j| <= U_j for every joint with a motor limit U_j > 0 (limit 0 =
/// unlimited, as in the coupled step); the COP rows, for each edge e of the scheduled support
/// polygon (inward unit normal n_e, offset d_e):  sum_k F_n,k (n_e . p_k - d_e) + s_e >= 0,
/// s_e >= 0, with p_k the patch positions at the frame start; the labels' rows below.
///
/// Labels (complementarity by active sets, at most max_rounds QPs): round 0 fixes every
/// scheduled-stance patch (p_k+ = (p_k,xy, ground height)) with a free force (the constraint
/// force, read after the solve). Then per patch:
///   static   fixed; stays static while F_n > 0 and |F_t,x| + |F_t,y| < mu F_n (the QP's pyramid)
///   sliding  height fixed, tangential motion free; force on the pyramid opposing the slip
///            direction u: F_t = -mu F_n u / |u|_1 (|F_t| = mu F_n along an axis), c >= 0;
///            becomes static when it does not move along u (<= 1e-9 m in the step), breaking
///            when F_n <= 0. A static patch that leaves the pyramid slides with u = -F_t / |F_t|
///            (u is kept for the frame's later rounds).
///   breaking F_n <= 0: released, c_k = 0, position free; becomes static again when its
///            end-of-step height falls below its ground height by more than the tolerance.
///   free     not scheduled to stand this frame: c_k = 0.
/// The rounds stop when the labels repeat the previous round's (converged) or an earlier
/// round's (a cycle: not converged), or after max_rounds. Static patches' coefficients are free
/// in the QP; the result gives their force as non-negative pyramid coefficients (possible
/// because a converged static force lies inside the pyramid).
#include <string>
#include <vector>

#include "core/types.h"
#include "motion/frame/dense_qp.h"
#include "motion/motion_spec.h"
#include "physics/coupling/condense_frame.h"

namespace skinbot::motion {

/// Contact label of one sole patch in a QPCC round.
enum class PatchLabel : char { kFree, kStatic, kSliding, kBreaking };

/// Word for a label ("free", "static", "sliding", "breaking") and one letter ('-', 'S', 'L', 'B').
const char* patchLabelName(PatchLabel l);
char patchLabelLetter(PatchLabel l);

/// One contact patch, in the order of the condensation's contact groups (force columns).
struct QpccPatch {
  /// Rows of the condensation's selected vertices (x_sel = 3 rows each) and their weights
  /// (>= 0, summing to 1; empty = uniform): p_k+ = sum_i w_i x_sel(rows_i).
  std::vector<int> rows;
  std::vector<double> weights;
  int foot = -1;                ///< foot index for the flatness term (-1: none)
  bool stance = false;          ///< scheduled to stand in this frame (round 0 fixes it)
  Vec3 p_start = Vec3::Zero();  ///< the patch position at the frame start (m, W)
  /// Height the patch's end-of-step position is held at when fixed or sliding (m, W): e.g. the
  /// ground plus the patch's mean height above its lowest vertex.
  double ground_height_m = 0;
  double flat_offset_m = 0;  ///< flatness target: height above its foot's patch mean (m)
};

/// Everything one frame's QP needs besides the condensation.
struct FrameQpccInput {
  std::vector<QpccPatch> patches;  ///< one per contact group of the condensation
  VecX dq_prev;                    ///< nv: tangent step of the previous frame
  VecX dq_target;                  ///< nv: qbar_next (-) q, the plan's next frame as a tangent step
  VecX tau_prev;                   ///< nj: torques of the previous frame (N·m)
  VecX torque_limit_nm;            ///< nj: motor limits U_j (N·m, > 0), 0 = unlimited
  /// The scheduled support polygon (counter-clockwise, m, W xy; physics::contact::supportPolygon);
  /// fewer than 3 vertices: no COP rows.
  std::vector<Vec2> support_polygon;
  double friction_mu = 0.8;   ///< Coulomb coefficient of the pyramid, >= 0
  double timestep_s = 0.005;  ///< the condensation's step (s, > 0)
};

struct FrameQpccOptions {
  FrameWeights weights;
  double slack_weight = 1e6;      ///< per m·N of COP violation (an exact penalty; > 0)
  double tikhonov = 1e-6;         ///< Tikhonov relative to each block's mean diagonal (> 0)
  double tikhonov_floor = 1e-12;  ///< smallest Tikhonov entry (objective units per unit², > 0)
  int max_rounds = 10;            ///< QPs per frame (>= 1)
  double penetration_tolerance_m = 1e-5;  ///< a released patch deeper than this is fixed again
  QpOptions qp;
};

/// One labelling round.
struct QpccRound {
  std::vector<PatchLabel> labels;  ///< the labels this QP was solved with
  QpStatus status = QpStatus::kNumerical;
  double objective = 0;  ///< full objective (with its constant) at the round's solution
  int iterations = 0;    ///< QP iterations
  double qp_s = 0;       ///< build + solve time of this round (s)
};

struct FrameQpccResult {
  bool ok = false;  ///< false: a round's QP did not reach kOptimal (see failure)
  QpStatus status = QpStatus::kNumerical;  ///< of the last QP
  std::string failure;                     ///< empty, or why (round, status, the solver's message)
  bool converged = false;                  ///< labels repeated the previous round's
  VecX tau;                                ///< nj joint torques (N·m)
  VecX c;                          ///< 5 #patches pyramid coefficients (N), >= 0 for every label
  std::vector<Vec3> patch_force;   ///< #patches ground force on the skin (N, W)
  std::vector<Vec3> patch_end;     ///< #patches predicted end-of-step positions (m, W)
  VecX dq;                         ///< nv predicted tangent step
  std::vector<PatchLabel> labels;  ///< final labels (of the accepted QP)
  std::vector<Vec2> slip_dir;      ///< #patches unit slip direction of sliding patches
  std::vector<QpccRound> rounds;
  VecX slack;               ///< #edges COP slack (m·N)
  double slack_total = 0;   ///< sum of the slacks (m·N)
  bool has_cop = false;     ///< total normal force > 0
  Vec2 cop = Vec2::Zero();  ///< sum F_n,k p_k / sum F_n,k (m, W xy, start positions)
  double cop_margin_m = 0;  ///< signed distance of the COP to the polygon (+ inside)
  double normal_force_n = 0;
  /// Weighted term values at the solution: smoothness, follow, orientation, torque_smoothness,
  /// no_sliding, slack (and the total, objective).
  double term_smoothness = 0, term_follow = 0, term_orientation = 0, term_torque = 0,
         term_no_sliding = 0, term_slack = 0, objective = 0;
  // Timings (s): the condensation's (copied from the CondensedFrame) and the QP rounds'.
  double assembly_s = 0, factorization_s = 0, solve_s = 0, condense_s = 0, qp_s = 0;
};

/// Solves one frame's QPCC on `cf` (per-patch condensation: DQ_f, X_f with 3 #patches
/// columns; x0 / X_* with 3 rows per selected vertex). Throws Error(kBadInput) naming the
/// input at fault (sizes, a row out of range, weights, mu, time step, options). A QP that does
/// not solve is returned with ok = false and the rounds so far (not thrown).
FrameQpccResult solveFrameQpcc(const physics::coupling::CondensedFrame& cf,
                               const FrameQpccInput& input, const FrameQpccOptions& options = {});

}  // namespace skinbot::motion
