#pragma once
/// The named stages of coupledStep (coupled_step.h), shared with condenseFrame. Internal to
/// physics/coupling: callers use coupledStep / condenseFrame. Every stage works in the buffers
/// of CoupledData (coupled_data.h) and allocates nothing once they are sized, except on error
/// paths (messages) and where noted.
///
///   coupledStep = checkActuation -> saveStartState -> predict -> runContactRounds -> commit
///                 -> reportStep
///   predict           (coupled_step.cpp)    skeleton M, h, glue Jacobian at q; joint drives;
///                                           the skin's backward-Euler terms; collision
///                                           candidates; initial active set; initial iterate
///   runContactRounds  (contact_rounds.cpp)  per round: constraints of the active set, the
///                                           Newton solve, torque saturation, contact labelling
///                                           (stick / slide / break)
///   solveRound        (coupled_newton.cpp)  Newton on Phi with a backtracking line search
///   assembleNewtonSystem (coupled_system.cpp) Phi, gradient, Hessian, glue elimination
///   pcgDirection      (coupled_pcg.cpp)     the direction by CG on a stale factorization
///   commit, reportStep (coupled_step.cpp)   q+, v+, x+, forces, torques; report figures
#include <string>

#include "core/types.h"
#include "physics/coupling/coupled_data.h"
#include "physics/coupling/coupled_model.h"
#include "physics/coupling/coupled_step.h"
#include "physics/fem/fem_data.h"

namespace skinbot::physics::coupling::stages {

/// Sizes and references of one step (cheap to build; no allocation).
struct StepContext {
  const CoupledModel& m;
  CoupledData& d;
  double dt;  ///< model.timestep_s (s)
  int nv, nx, ng, nj;
  int base;  ///< index of the first joint dof in v (6 with a floating base, else 0)
  CoupledSolverOptions solver;  ///< fast path or reference (coupled_data.h)
};

StepContext makeContext(const CoupledModel& m, CoupledData& d,
                        const CoupledSolverOptions& solver = {});

/// "coupled step <index>", for messages; built only when a message is.
std::string stepName(int step_index);

/// Motor torque limit of joint j (N·m; <= 0: none).
double torqueLimit(const CoupledModel& m, int j);

// ---- predict (coupled_step.cpp) ----

/// Keeps the step's start state (q, v, skin x and velocity) in d.ws for restoreStartState,
/// and q_start for the glue.
void saveStartState(CoupledData& d);

/// Predict: skeleton terms, joint drives, the skin's backward-Euler terms and external forces,
/// self-collision candidates, the initial active set and the initial iterate (skeleton
/// predictor w = dt v; skin at x_hat, or at the collision-free x_n when self-collision
/// candidates exist: the predictor may have crossed a sheet).
void predict(const StepContext& c, const Actuation& act, CoupledStepReport& rep);

// ---- assembly (coupled_system.cpp) ----

/// Backward-Euler terms of the skin's incremental potential for a step from (x, v) in d.fem:
/// x_ref = x, x_hat = x + dt v, force = gravity (the caller adds its external forces).
void setSkinStepTerms(const CoupledModel& m, CoupledData& d, double dt);

/// Skeleton potential Phi_r(w) = |w - dt v|^2_M / (2 dt^2) + w^T D w / (2 dt) + h^T w - tau^T w
/// (plus the implicit servo springs) at d.mb's M, h; gradient g (nv) and Hessian Hs (nv x nv)
/// where not null.
double skeletonPotential(const StepContext& c, const JointSetup& js, const VecX& w, VecX* g,
                         MatX* Hs);

/// Glue dofs of y (3 #V) from w (nv), exactly: y_G = R(q (+) w) r + t(q (+) w); with `jacobian`
/// also d.Jg = d y_G / d w at q (+) w (root rotation: body-frame derivative, exact at w = 0).
/// Leaves d.mb at q (+) w.
void setGlueDofs(const StepContext& c, const VecX& q_start, const VecX& w, VecX& y, bool jacobian);

/// What assembleNewtonSystem returns besides the matrices in d.
struct SystemValues {
  double phi = 0;          ///< Phi at (w, y) (J)
  double resid = 0;        ///< max |gradient| over free skin dofs and non-imposed skeleton dofs
  double collision_s = 0;  ///< time in the collision penalties (s)
};

/// The Newton system at (w, y): d.S (skeleton block incl. the skin through the glue), d.g_w,
/// d.grad (full skin gradient), d.H (full skin Hessian), d.Hff (constrained dofs -> identity),
/// d.P (= H Jg on free rows coupled to the glue, zero elsewhere), d.ws.PG, d.ws.gG, d.ws.gF.
/// Sets y's glue dofs from w (setGlueDofs).
SystemValues assembleNewtonSystem(const StepContext& c, const VecX& q_start, const JointSetup& js,
                                  const VecX& w, VecX& y);

/// Symbolic analysis on the first factorization and after a self-collision pattern change.
/// Before the first analysis, d.factor is made simplicial or supernodal as `simplicial` says
/// (CoupledSolverOptions::simplicial_factor); later calls keep the kind it has.
void analyzeIfNeeded(CoupledData& d, bool simplicial = false);

// ---- Newton (coupled_newton.cpp) ----

/// The merit Phi(w, y) = the skin's incremental potential + skin collision penalties + the
/// skeleton potential, with y's glue dofs set from w first (J; +infinity where a tet inverts).
double meritValue(const StepContext& c, const JointSetup& js, const VecX& w, VecX& y,
                  CoupledStepReport& rep);

/// The directional derivative of Phi along (d.dw, d.dy) at the assembled iterate (J): d.g_w
/// already holds the skin's pull through the glue (Jg^T g_G), and d.dy is zero on the glue
/// dofs, so it is g_w . dw + g_F . dy.
double meritSlope(const StepContext& c);

struct NewtonResult {
  int iterations = 0;
  bool converged = false;
  double residual = 0;  ///< last max free residual (N)
};

/// Minimizes Phi over (d.w, free dofs of d.y) with this round's constraints (d.constrained_dof,
/// d.fem.terms) from the current d.w, d.y; leaves d.grad and d.g_w (including the skin's pull
/// through the glue) at the final iterate. Adds its timings to rep. Throws Error(kNumerical)
/// naming the step on a non-finite gradient or step, or a failed line search.
NewtonResult solveRound(const StepContext& c, const JointSetup& js, const fem::NewtonOptions& opt,
                        CoupledStepReport& rep);

// ---- stale-factor PCG (coupled_pcg.cpp) ----

/// The Newton direction (d.dw, d.dy, d.ws.dyg) of the assembled system by conjugate gradients
/// on the full coupled system, preconditioned with the last block factorization (d.factor,
/// d.Y, d.ws.schur; requires d.ws.pcg_ready), to a largest free linear residual of
/// max(pcg_forcing resid, pcg_floor_fraction force_tol) (N). Returns false (the direction is
/// then unusable: refactor) when it needs more than stale_factor_pcg_iterations iterations,
/// stagnates, meets non-positive curvature or gives no descent; else sets `slope`, the
/// directional derivative of Phi along it (J). Adds its time and counts to rep.
bool pcgDirection(const StepContext& c, const JointSetup& js, double resid, double force_tol,
                  CoupledStepReport& rep, double& slope);

// ---- contact rounds (contact_rounds.cpp) ----

/// Initial active set of the step: every candidate in contact restarts as kStick at its
/// current (x, y); a free one whose predictor x_hat is below the ground becomes kStick.
/// With `warm` (CoupledSolverOptions::warm_start_contacts) a vertex that ended the previous
/// step sliding starts sliding along d.ws.slide_dir with its last normal force.
void initialActiveSet(const CoupledModel& m, CoupledData& d, bool warm = false);

/// The active-set rounds of one step (at most contact.max_rounds), each a solveRound; updates
/// d.contact_mode, d.contact_force, d.contact_anchor and d.ws.joints (saturation) and the
/// report's round, iteration and convergence counts.
void runContactRounds(const StepContext& c, const fem::NewtonOptions& newton,
                      CoupledStepReport& rep);

}  // namespace skinbot::physics::coupling::stages
