#pragma once
/// Per-state caches and workspaces of the multibody algorithms (Pinocchio-style Data).
///
/// A Data is sized once for one Model by its constructor; after that no algorithm allocates.
/// Algorithms are free functions algo(model, data, inputs) that fill the fields named in their
/// documentation. A Data must only be used with the Model it was built for (the algorithms check
/// the sizes and throw Error(kBadInput) on a mismatch).
///
/// Spatial conventions (see spatial.h): spatial motion vectors are [w; v_O] and spatial force
/// vectors are [n_O; f], both in world axes and taken about the world origin O. With
/// n = numLinks, nv = model.nv(): link k >= 1 is driven by joint k-1 whose rate is
/// v[link_dof[k]]. A fixed-base root link sits at the world origin with R_WR = identity.
#include <vector>

#include "core/types.h"
#include "physics/multibody/model.h"

namespace skinbot::physics::multibody {

struct Data {
  /// Validates `model` (validateModel: Error naming the link at fault) and sizes every field.
  explicit Data(const Model& model);

  /// Throws Error(kBadInput) naming `function` when this Data was not sized for `model`.
  void checkMatches(const Model& model, const char* function) const;

  // ---- sizes and topology (fixed at construction) ----
  int num_links = 0;  ///< n
  int nq = 0;         ///< model.nq()
  int nv = 0;         ///< model.nv()
  /// n: index in v of the rate of the joint driving link k; -1 for the root link.
  std::vector<int> link_dof;
  /// nv: parent of each dof in the kinematic tree (-1: none). The six root dofs form a chain
  /// 0 <- 1 <- ... <- 5; a joint dof's parent is the last dof of its parent link. M(i, j) can be
  /// non-zero only when one of i, j is an ancestor of the other (the sparsity used by tree_ldlt).
  std::vector<int> dof_parent;
  /// nv: viscous damping coefficient per dof (N·m·s/rad; 0 for the root dofs), the diagonal of D.
  VecX damping;

  // ---- kinematics: forwardKinematics(q) ----
  std::vector<Mat3> R_WL;    ///< n: orientation of link frame L in world
  std::vector<Vec3> p_WL;    ///< n: origin of link frame L in world (m)
  std::vector<Vec3> p_WCom;  ///< n: link centre of mass in world (m)
  /// n: motion subspace of the joint driving link k (spatial, world axes, about O):
  /// [a_W; p_WL x a_W] with a_W the unit joint axis in world. Entry 0 (root) is zero.
  std::vector<Vec6> S;
  /// 6 x 6: motion subspace of the floating root's six dofs (zero for a fixed base). Columns
  /// 0..2 ([0; e_i]) are the world-frame translations, columns 3..5 ([R_WR e_i; p_WR x R_WR e_i])
  /// the rotations about the root frame's axes, matching v = [v_WR_W, w_WR_R, ...].
  Mat6 S_root = Mat6::Zero();
  /// n: spatial inertia of each link about O in world axes (kg, kg·m, kg·m²).
  std::vector<Mat6> I_O;

  // ---- velocities: forwardKinematics(q, v) ----
  /// n: spatial velocity [w_WL_W; v_O] of each link (world axes, about O; rad/s, m/s). The
  /// velocity of a point P fixed in link k is V[k].tail<3>() + V[k].head<3>().cross(p_WP).
  std::vector<Vec6> V;

  // ---- dynamics workspaces ----
  std::vector<Vec6>
      A;  ///< n: spatial acceleration of each link (RNEA; includes -g, see computeRnea)
  std::vector<Vec6> F;   ///< n: spatial force transmitted by each link's joint (RNEA, J^T f)
  std::vector<Mat6> Ic;  ///< n: composite (subtree) spatial inertia about O, world axes (CRBA)
  MatX M;                ///< nv x nv: joint-space mass matrix (symmetric, both triangles filled)
  VecX h;                ///< nv: bias forces C(q,v) v + g(q) (MuJoCo's qfrc_bias; gravity included)
  VecX tau;              ///< nv: generalized forces from inverseDynamics
  VecX tau_ext;          ///< nv: generalized external forces sum_k J_k^T w_k
  VecX ddq;              ///< nv: generalized accelerations from forwardDynamics
  VecX rhs;              ///< nv: right-hand side workspace of the solves
  VecX dv;               ///< nv: tangent-step workspace (v dt) of semiImplicitStep
  /// nv x nv: tree L^T D L factor of M (forwardDynamics) or of M + dt D (semiImplicitStep),
  /// lower triangle (see tree_ldlt.h).
  MatX M_factor;

  // ---- centre of mass: centerOfMass / comJacobian ----
  Vec3 com = Vec3::Zero();           ///< whole-robot centre of mass in world (m)
  double total_mass = 0.0;           ///< sum of link masses (kg)
  MatX Jcom;                         ///< 3 x nv: d com / d v (world axes)
  std::vector<double> subtree_mass;  ///< n: mass of the subtree rooted at each link (kg)
  std::vector<Vec3> subtree_mc;      ///< n: sum of m_i p_WCom_i over each subtree (kg·m)

  // ---- Jacobian workspace: linkJacobian ----
  /// 6 x nv: rows 0..2 the world-frame linear velocity of the requested point, rows 3..5 the
  /// world-frame angular velocity of its link, per unit generalized velocity.
  MatX J;
};

}  // namespace skinbot::physics::multibody
