#pragma once
/// One time step of the two-way coupled skinned robot (DESIGN.md "Coupling", "Contact").
///
/// Unknowns: the skeleton's tangent step w = dt v+ (semi-implicit: M and h at the start of the
/// step) and the skin positions x+ (backward Euler). The glue constraint
/// C(q, x) = R(q) r + t(q) - x_c = 0 is eliminated rather than kept with Lagrange multipliers:
/// glue dofs are set to R(q (+) w) r + t(q (+) w) at every Newton iterate (so C = 0 up to
/// round-off), which gives the same dq, du and lambda per Newton step as the KKT system of
/// DESIGN.md (lambda = the skin potential's gradient at the glue dofs; checked in
/// coupling_step_test) while the Schur complement needs only nv right-hand sides instead of
/// 3 #glue. The
/// combined potential
///   Phi(w, x) = |w - dt v|^2_M / (2 dt^2) + w^T D w / (2 dt) + (h - tau)^T w + E_skin(x)
/// (plus the implicit servo springs) is minimized by Newton with a backtracking line search.
/// Ground contact: active-set rounds (seed paper): stick vertices are held (x, y at their
/// anchor, z on the ground), sliding ones held in z with Coulomb friction mu f_n against the
/// slip, breaking ones released; at most contact.max_rounds re-solves. Friction is the exact
/// Coulomb cone |f_t| <= mu f_n (not a polyhedral approximation).
/// Collisions (model.collision, skin_collision.h): skin-bracing capsules and skin
/// self-collision are penalty terms of Phi (value, gradient, PSD Hessian: implicit, and part of
/// the condensation's matrices). With self-collision candidates the Newton iterate starts at
/// x_n instead of x_hat (the predictor may have crossed a sheet), and the factorization is
/// re-analyzed when the candidate set (the Hessian's pattern) changes between steps.
#include "core/types.h"
#include "physics/coupling/condense_frame.h"  // condenseFrame, CondensedFrame, ContactGroup
#include "physics/coupling/coupled_data.h"
#include "physics/coupling/coupled_model.h"
#include "physics/fem/fem_data.h"

namespace skinbot::physics::coupling {

/// Actuation for one step; every vector has one entry per joint (model.skeleton.numJoints()).
struct Actuation {
  std::vector<JointDrive> drive;  ///< per joint; empty = all kTorque
  VecX torque_nm;                 ///< kTorque joints (N·m); empty = zero
  VecX target_rad;                ///< kServo / kImposed joints: angle at the end of the step
  VecX skin_force_n;  ///< 3 #V external forces on skin vertices (N, world); empty = none
};

/// Advances data by model.timestep_s: a short driver over named stages (coupled_stages.h):
/// predict, then the contact rounds (each a Newton solve with line search on Phi, torque
/// saturation and stick / slide / break labelling), then commit and report.
/// Allocation: after the first step, none outside CHOLMOD (which allocates inside its numeric
/// factorization and solves; coupled_step_alloc_test), except with self-collision (the per-step
/// broad phase and the extended Hessian pattern), with skin-bracing capsules (the penalty's
/// Jacobian temporaries), on skins with >= 2048 tets (ElasticEnergy starts its second thread per
/// evaluation), for the debug line of a Newton solve past 25 iterations, and on error paths.
/// Throws Error(kBadInput) on size mismatches and Error(kNumerical) (the state is left
/// unchanged) when the step produces non-finite values or inverts a skin tetrahedron that the
/// line search cannot avoid.
CoupledStepReport coupledStep(const CoupledModel& model, CoupledData& data, const Actuation& act,
                              const fem::NewtonOptions& newton = {},
                              const CoupledSolverOptions& solver = {});

/// Total mechanical energy (J): skeleton kinetic + gravity, skin kinetic + elastic + gravity.
double totalEnergy(const CoupledModel& model, CoupledData& data);

/// Total linear momentum (kg·m/s) and angular momentum about the world origin (kg·m²/s).
void totalMomentum(const CoupledModel& model, CoupledData& data, Vec3& linear, Vec3& angular);

/// Glue points R(q) r + t(q) of every glue vertex at configuration q (3 #glue, m).
VecX gluePoints(const CoupledModel& model, CoupledData& data, const Eigen::Ref<const VecX>& q);

}  // namespace skinbot::physics::coupling
