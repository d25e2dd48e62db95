#pragma once
/// CoupledData: the state of a skinned robot (skeleton q, v; skin x, v; glue forces; contact
/// active set) and every workspace of the coupled step, sized once for one CoupledModel so that
/// coupledStep allocates nothing after its first step (coupled_step_alloc_test).
#include <Eigen/Cholesky>  // Eigen::LDLT held by the step workspace (no Dense, no Geometry)
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "core/types.h"
#include "physics/coupling/coupled_model.h"
#include "physics/fem/fem_data.h"
#include "physics/linalg/sparse_cholesky.h"
#include "physics/multibody/data.h"

namespace skinbot::physics::coupling {

/// Contact mode of one candidate vertex.
enum class ContactMode : char { kFree, kStick, kSlide };

/// How coupledStep solves each round's Newton system (the speed work of issue 12). The defaults
/// are the fast path; reference() is the behaviour before it (a fresh factorization at every
/// Newton iterate), kept to measure the fast path's error against (coupled_newton_test,
/// tests/bench/bench_walk.cpp).
struct CoupledSolverOptions {
  /// Newton stops when the largest free force residual is at most this fraction of the robot's
  /// weight (skeleton + skin, N), or at NewtonOptions::residual_tolerance_n if larger. (0, 1).
  double force_tolerance_fraction = 1e-5;
  /// Simplicial CHOLMOD factorization of the skin system (false: supernodal, the reference).
  /// The same result to round-off (1e-15 m on the walking beetle). Off by default: measured on
  /// the walking beetle (bench_walk), a simplicial factorization is 17% faster at 1,500 vertices
  /// but 29% slower at 3,000, and its 19-column solves are 1.4x (1.5k) to 2.6x (3k) slower.
  bool simplicial_factor = false;
  /// Start each step's contact rounds from the previous step's labels: vertices that ended it
  /// sliding start sliding along their last slip direction with their last normal force
  /// (false: every contact restarts as stick, the reference). Off by default: it saves a
  /// quarter of the rounds on the walking beetle but lands on another active set, 5 mm of skin
  /// and 0.01 rad of joint angle from the reference in 0.08 s (noise floor 5e-8 m, 2e-7 rad;
  /// measured at 500 vertices, coupled_newton_test's case).
  bool warm_start_contacts = false;
  /// Newton iterates of a round that may reuse the round's last numeric factorization (a chord
  /// step, re-solved with the current gradient and coupling) before a fresh one; a fresh one
  /// is also made when the residual falls by less than half or the step is not a descent
  /// direction. A later round of the step starts with a chord step on the factor of the
  /// round before when its constraints only add to that factor's (no dof released).
  /// NewtonOptions::max_iterations then bounds the fresh (Newton) iterations, the chord steps
  /// between them are extra, and only a negligible Newton step counts as convergence.
  /// 0: a fresh factorization at every iterate (the reference). >= 0. Not used while
  /// stale_factor_pcg_iterations > 0 (the default).
  int max_factor_reuse = 3;
  /// Inexact contact rounds: a round whose active set is still being found stops after this
  /// many fresh Newton iterations (plus their chord steps) and relabels on that iterate; once
  /// a round leaves the labels and drives unchanged, the same active set is solved to the full
  /// force tolerance and checked again, so a step ends only on labels consistent with a
  /// converged solve, as in the reference. 0: every round is solved to tolerance (the
  /// reference). >= 0. Off by default: measured on the walking beetle (bench_walk, 1,500
  /// vertices, 2 iterations) it saves 35% of the step's CPU time (29 -> 21 Newton iterations,
  /// 22 -> 15 factorizations per step) but, like warm_start_contacts, lands on another
  /// consistent active set: 0.83 mm of root, 0.018 rad of joint angle and 3.4 mm of skin from
  /// the reference after 0.5 s at 1,000 vertices (noise floor 7e-8 m, 4e-7 rad).
  int inexact_round_iterations = 0;
  /// Stale-factor preconditioned conjugate gradients (issue 12): each Newton direction solves
  /// the full coupled system (free skin dofs + skeleton dofs, imposed joints held) by CG,
  /// preconditioned with the last fresh block factorization (CHOLMOD factor of Hff, Hff^-1 P
  /// and the skeleton Schur complement, from an earlier iterate, round or step: one solve with
  /// the old factor per CG iteration). A fresh factorization (and an exact direction) is made
  /// when CG needs more than this many iterations, stagnates or meets non-positive curvature,
  /// and when no preconditioner exists yet. Constrained rows of Hff then hold the Hessian's
  /// diagonal instead of 1 (a dof a later round releases is preconditioned at its scale; the
  /// step is the same: constrained dofs move by zero either way). Replaces the chord steps of
  /// max_factor_reuse. 0: off (direct solves). >= 0. Measured on the walking beetle (bench_walk,
  /// OPENBLAS_NUM_THREADS=1, CPU per 5 ms step, chord steps -> PCG): 0.90 -> 0.42 s at 1,500
  /// vertices (21.8 -> 2.5 factorizations, 174 CG iterations per step), 1.62 -> 0.91 s at
  /// 3,000 (18.2 -> 3.2, 224); Newton iterations 29 -> 27 and 27 -> 25. 30 was the best limit
  /// measured (1,500 vertices: 20 gave 0.47 s, 40 0.38-0.40 s, 60 0.54 s, within the load's
  /// noise); pcg_forcing 1e-2 against 3e-3 (0.40 s) and 3e-2 (0.45 s), 1e-1 took 35 Newton
  /// iterations. The Hessian diagonal on constrained rows (against 1): 2.5 against 3.7
  /// factorizations and 174 against 132 CG iterations per step at 1,500 vertices (CPU time
  /// the same within noise; at 500 vertices 33 against 28 factorizations in 16 steps); on the
  /// reference path the states are bit for bit the same either way. Difference to the reference
  /// at its noise floor (bench_walk's BM_WalkAccuracy_beetle, 1,500 vertices over 1 s: 6.3e-8 m
  /// root, 8.5e-7 rad, 1.4e-7 m skin against 4.5e-8 m, 8.1e-7 rad, 2.0e-7 m between the
  /// reference and itself at half its force tolerance; 1,000 vertices over 0.5 s and 3,000 over
  /// 0.2 s alike). Momentum is kept to the CG tolerance, not to round-off (1.1e-7 relative on
  /// skin_collision_test's two sheets, 5e-12 with direct solves).
  int stale_factor_pcg_iterations = 30;
  /// PCG stops when the largest free residual of the linear system (N, N·m, over the dofs of
  /// the Newton residual) is at most this fraction of the current Newton residual, or at most
  /// pcg_floor_fraction of the Newton force tolerance if that is larger (an inexact Newton
  /// forcing term in physical units). (0, 1).
  double pcg_forcing = 1e-2;
  /// See pcg_forcing. (0, 1].
  double pcg_floor_fraction = 0.1;
  /// The reference path: the behaviour before issue 12's speed work (supernodal, a fresh
  /// factorization at every Newton iterate, every contact restarting as stick); it differs from
  /// the defaults only in max_factor_reuse and stale_factor_pcg_iterations.
  static CoupledSolverOptions reference() {
    CoupledSolverOptions o;
    o.simplicial_factor = false;
    o.warm_start_contacts = false;
    o.max_factor_reuse = 0;
    o.inexact_round_iterations = 0;
    o.stale_factor_pcg_iterations = 0;
    return o;
  }
};

/// What one coupled step did (also kept in CoupledData::last).
struct CoupledStepReport {
  int step_index = 0;
  int newton_iterations = 0;  ///< summed over contact rounds
  int contact_rounds = 0;
  bool contact_converged = true;  ///< false: max_rounds reached with the active set changing
  bool newton_converged = true;   ///< false in any round: max iterations reached
  int saturated_joints = 0;       ///< joints whose torque hit the motor limit
  int stick_contacts = 0, slide_contacts = 0;
  double contact_normal_force_n = 0;  ///< total ground normal force (N)
  double glue_violation_max_m = 0;    ///< max |x_glue - (R(q+) r + t(q+))| after the step (m)
  double penetration_max_m = 0;  ///< max depth of a skin vertex below the ground after the step
  double residual_n = 0;         ///< last max |gradient| over free dofs (N)
  // Collisions (skin_collision.h) at the last Newton iterate.
  int capsule_contacts = 0;        ///< skin vertices inside a capsule's r + margin
  int self_contacts = 0;           ///< self-collision pairs closer than d_hat
  int self_candidates = 0;         ///< self-collision candidate pairs of the step
  double capsule_depth_max_m = 0;  ///< max depth of a skin vertex inside a capsule radius
  double self_gap_min_m = 0;       ///< smallest active self-collision distance (m)
  double energy_j = 0;             ///< total mechanical energy after the step (J)
  // Wall-clock breakdown (s).
  /// assembly_s includes collision_s (penalty evaluations, the broad phase and the extended
  /// pattern's set-up); factorization_s includes re-analyses after a self-collision pattern change.
  double assembly_s = 0, factorization_s = 0, solve_s = 0, skeleton_s = 0, total_s = 0;
  double collision_s = 0;
  double line_search_s = 0;  ///< merit evaluations of the line searches (s)
  int factorizations = 0;    ///< numeric factorizations of the skin system in the step
  // Stale-factor PCG (CoupledSolverOptions::stale_factor_pcg_iterations).
  double cg_s = 0;            ///< time in PCG (its factor solves included; not in solve_s) (s)
  int cg_iterations = 0;      ///< CG iterations, those of abandoned solves included
  int pcg_directions = 0;     ///< Newton directions found by PCG
  int pcg_abandoned = 0;      ///< PCG solves abandoned for a fresh factorization
};

/// How each joint is driven in the current contact round of a step (per joint, nj entries).
/// Starts from the Actuation; a servo or imposed joint whose torque exceeds its motor limit
/// becomes kTorque at the limit for the step's remaining rounds.
struct JointSetup {
  std::vector<JointDrive> drive;  ///< per joint
  VecX torque_nm;                 ///< kTorque joints: applied torque, clamped to the limit (N·m)
  VecX target_step_rad;           ///< kServo / kImposed joints: target - q_j at the start (rad)
};

/// Per-step buffers of coupledStep and its stages (coupled_step.cpp, coupled_system.cpp,
/// coupled_newton.cpp, contact_rounds.cpp), sized by the CoupledData constructor. Sizes:
/// nq, nv skeleton; nx = 3 #V skin dofs; ng = #glue; nj joints; nc = #contact candidates.
struct CoupledStepWorkspace {
  // ---- start of the step (restored when a step fails) ----
  VecX q_start;     ///< nq
  VecX v_start;     ///< nv
  VecX x_start;     ///< nx (m, world)
  VecX xd_start;    ///< nx (m/s, world)
  VecX base_force;  ///< nx: gravity plus Actuation::skin_force_n (N, world)
  JointSetup joints;
  std::vector<Vec2> slide_dir;  ///< nc: unit slip direction (x, y) of sliding candidates
  // ---- Newton system (assembleNewtonSystem) ----
  MatX Hs;       ///< nv x nv: skeleton Hessian of Phi (incl. servo springs and capsule terms)
  MatX PG;       ///< 3 ng x nv: H_GG Jg (the glue rows of P before they are zeroed)
  VecX gG;       ///< 3 ng: skin gradient at the glue dofs (= glue force on the skin, N)
  VecX gF;       ///< nx: skin gradient with constrained dofs zeroed (N)
  VecX skel_r;   ///< nv: w - dt v (skeleton potential)
  VecX skel_Mr;  ///< nv: M (w - dt v)
  VecX q_trial;  ///< nq: q (+) w at which the glue dofs are set
  // ---- Newton direction (Schur complement on the skeleton) ----
  MatX Sc;                  ///< nv x nv: S - P^T Hff^-1 P
  VecX schur_rhs;           ///< nv
  Eigen::LDLT<MatX> schur;  ///< factorization of Sc
  VecX dyg;                 ///< 3 ng: glue-dof motion Jg dw (m)
  VecX nv_tmp;              ///< nv: product temporary (keeps Eigen's evaluation order)
  /// nx: constrained_dof when d.factor was last factorized; factor_in_step: that was in this
  /// step (a later round may reuse it when it frees no dof, CoupledSolverOptions).
  std::vector<char> factor_constrained;
  bool factor_in_step = false;
  // ---- stale-factor PCG (coupled_pcg.cpp): the preconditioner is d.factor with d.Y and schur
  // from the last newtonDirection; pcg_ready false until one ran (condenseFrame clears it) ----
  bool pcg_ready = false;
  VecX cg_rw, cg_zw, cg_pw, cg_qw, cg_sw;  ///< nv: residual, preconditioned, direction, K p, tmp
  VecX cg_ry, cg_zy, cg_py, cg_qy, cg_t;   ///< nx: the same for the skin; factor-solve output
  // ---- commit ----
  VecX q_next;      ///< nq
  VecX v_next;      ///< nv
  VecX xd_next;     ///< nx
  VecX glue_exact;  ///< 3 ng: R(q+) r + t(q+) (m)
};

struct CoupledData {
  /// Rest state: skeleton at `q0` with zero velocity, skin at its rest positions (which must be
  /// the positions at q0: the glue points p_LP are computed for them by the caller).
  CoupledData(const CoupledModel& model, const VecX& q0);

  // ---- state ----
  VecX q, v;           ///< skeleton configuration (nq) and velocity (nv), model.h conventions
  multibody::Data mb;  ///< skeleton caches
  fem::FemData fem;    ///< skin state fem.x, fem.v (3 #V, m and m/s, world) and workspaces
  VecX tau;            ///< nv generalized forces applied by the motors in the last step (N·m)
  VecX glue_force;     ///< 3 #glue force on the skin at each glue vertex in the last step (N)
  std::vector<ContactMode> contact_mode;  ///< per contact candidate
  std::vector<Vec3> contact_force;        ///< per candidate: ground force on the skin (N)
  std::vector<Vec2> contact_anchor;       ///< per candidate: stick position (x, y) (m)
  int step_index = 0;
  CoupledStepReport last;

  // ---- workspaces ----
  std::vector<int> candidates;        ///< contact candidate vertices (resolved)
  std::vector<char> glue_dof;         ///< 3 #V: 1 on glue dofs
  std::vector<int> glue_row_of_dof;   ///< 3 #V: row of the dof in Jg (3 glue + axis), or -1
  std::vector<char> constrained_dof;  ///< 3 #V: glue or contact-fixed this round
  MatX Jg;                            ///< 3 #glue x nv: glue point Jacobian at q
  VecX phi0;                          ///< 3 #glue: glue points at q (m)
  Eigen::SparseMatrix<double> H;      ///< full skin Hessian (lower) of the incremental potential
                                      ///< plus the collision penalties
  Eigen::SparseMatrix<double> H_fem;  ///< FEM part of H when self-collision extends the pattern
  SkinCollisionData collision;        ///< resolved collision sets, this step's candidates
  CollisionStats collision_stats;     ///< at the last assembled iterate
  Eigen::SparseMatrix<double> Hff;    ///< H with constrained rows/cols replaced by identity
  linalg::SparseCholesky factor;
  VecX grad, y, y_trial, w, w_trial, dw, dy, z, g_w;
  MatX P, Y, S;
  CoupledStepWorkspace ws;  ///< per-step buffers of coupledStep
};

}  // namespace skinbot::physics::coupling
