#pragma once
/// One frame condensed for the motion optimizer (DESIGN.md "Condensation", seed paper eq. 10):
/// the coupled step (coupled_step.h) linearized at the current state as affine functions of the
/// joint torques and the contact forces.
#include <Eigen/Core>
#include <vector>

#include "core/types.h"
#include "physics/coupling/coupled_data.h"
#include "physics/coupling/coupled_model.h"

namespace skinbot::physics::coupling {

/// The step linearized at the current state (one Newton iteration from the predictor, every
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

/// Contact vertices sharing one force variable f (3, N, world): vertex i carries weights[i] f.
/// E.g. a sole patch (DESIGN.md: 5 per foot) with lumped-mass or area weights summing to 1.
struct ContactGroup {
  std::vector<int> vertices;    ///< skin vertices, not glued
  std::vector<double> weights;  ///< one per vertex; empty = uniform 1 / #vertices
};

/// Condenses the next step of `data` (state unchanged). contact_vertices and selected_vertices
/// are skin vertex indices (glue vertices may be selected, not contact). One force variable
/// (3 entries) per contact vertex ("per-vertex"). Leaves the linearized system in data (H, grad,
/// Jg, P, S, g_w, constrained_dof and the factor of Hff), as the frame-solve benchmark reads it.
/// Throws Error(kBadInput) naming the vertex or group at fault.
CondensedFrame condenseFrame(const CoupledModel& model, CoupledData& data,
                             const std::vector<int>& contact_vertices,
                             const std::vector<int>& selected_vertices);

/// As above with one force variable per group ("per-patch": 3 #groups columns in the solve
/// instead of 3 #contact vertices). DQ_f, X_f, L_f have 3 #groups columns. The per-vertex form
/// is the special case of singleton groups with weight 1. Skin rows are computed only for the
/// selected vertices and the neighbours of glue dofs.
CondensedFrame condenseFrame(const CoupledModel& model, CoupledData& data,
                             const std::vector<ContactGroup>& contact_groups,
                             const std::vector<int>& selected_vertices);

}  // namespace skinbot::physics::coupling
