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

/// Advances data by model.timestep_s. Throws Error(kBadInput) on size mismatches and
/// Error(kNumerical) (the state is left unchanged) when the step produces non-finite values or
/// inverts a skin tetrahedron that the line search cannot avoid.
CoupledStepReport coupledStep(const CoupledModel& model, CoupledData& data, const Actuation& act,
                              const fem::NewtonOptions& newton = {});

/// One frame condensed for the motion optimizer (DESIGN.md "Condensation", seed paper eq. 10):
/// the step linearized at the current state (one Newton iteration from the predictor, every
/// joint torque-driven, no contact constraints) as affine functions of the joint torques tau
/// (nj, N·m) and the forces f on the contact vertices (3 #contact, N, world):
///   dq     = dq0  + DQ_tau tau  + DQ_f f     (nv: tangent step, q+ = q (+) dq)
///   x_sel  = x0   + X_tau tau   + X_f f      (3 #selected: positions at the end of the step, m)
///   lambda = l0   + L_tau tau   + L_f f      (3 #glue: glue force on the skin, N)
/// Built with one factorization of the free-skin matrix and one multi-column solve with
/// nv + 3 #contact right-hand sides (the glue is eliminated, so no 3 #glue-column solve).
///
/// Friction pyramid (DESIGN.md: F = n F_n + D F_t, four tangent directions): f is in world
/// axes; a pyramid QP substitutes f_k = pyramid_basis * [F_t (4); F_n] per contact variable
/// (DQ_f * blockdiag(pyramid_basis) etc.), with F_t, F_n >= 0 and sum F_t <= mu F_n. The
/// coupled step itself keeps the exact Coulomb cone.
struct CondensedFrame {
  VecX dq0, x0, l0;
  MatX DQ_tau, DQ_f, X_tau, X_f, L_tau, L_f;
  /// Columns: the tangent directions d1..d4 = +x, +y, -x, -y and the normal n = +z (ground).
  Eigen::Matrix<double, 3, 5> pyramid_basis =
      (Eigen::Matrix<double, 3, 5>() << 1, 0, -1, 0, 0, 0, 1, 0, -1, 0, 0, 0, 0, 0, 1).finished();
  double assembly_s = 0, factorization_s = 0, solve_s = 0, total_s = 0;
};

/// Condenses the next step of `data` (state unchanged). contact_vertices and selected_vertices
/// are skin vertex indices (glue vertices may be selected, not contact). One force variable
/// (3 entries) per contact vertex ("per-vertex").
CondensedFrame condenseFrame(const CoupledModel& model, CoupledData& data,
                             const std::vector<int>& contact_vertices,
                             const std::vector<int>& selected_vertices);

/// Contact vertices sharing one force variable f (3, N, world): vertex i carries weights[i] f.
/// E.g. a sole patch (DESIGN.md: 5 per foot) with lumped-mass or area weights summing to 1.
struct ContactGroup {
  std::vector<int> vertices;    ///< skin vertices, not glued
  std::vector<double> weights;  ///< one per vertex; empty = uniform 1 / #vertices
};

/// As above with one force variable per group ("per-patch": 3 #groups columns in the solve
/// instead of 3 #contact vertices). DQ_f, X_f, L_f have 3 #groups columns. The per-vertex form
/// is the special case of singleton groups with weight 1. Skin rows are computed only for the
/// selected vertices and the neighbours of glue dofs.
CondensedFrame condenseFrame(const CoupledModel& model, CoupledData& data,
                             const std::vector<ContactGroup>& contact_groups,
                             const std::vector<int>& selected_vertices);

/// Total mechanical energy (J): skeleton kinetic + gravity, skin kinetic + elastic + gravity.
double totalEnergy(const CoupledModel& model, CoupledData& data);

/// Total linear momentum (kg·m/s) and angular momentum about the world origin (kg·m²/s).
void totalMomentum(const CoupledModel& model, CoupledData& data, Vec3& linear, Vec3& angular);

/// Glue points R(q) r + t(q) of every glue vertex at configuration q (3 #glue, m).
VecX gluePoints(const CoupledModel& model, CoupledData& data, const Eigen::Ref<const VecX>& q);

}  // namespace skinbot::physics::coupling
