#pragma once
/// Skin collisions by penalty forces (seed paper: "skin-skeleton collisions can occur between
/// the skin and the bracing unit"; DESIGN.md "Contact": skin self-collision and skin-bracing
/// collisions use penalty forces). Both are terms of the coupled step's Newton potential, so
/// they are implicit and enter the condensation's skin and skeleton blocks:
///
/// * Skin vs bracing: each link's printed body / bracing is a capsule (segment p0_L..p1_L fixed
///   in the link frame, radius r). A skin vertex closer than r + margin to the segment gets
///   E = k/2 (r + margin - d)^2, acting on the vertex and, through the point Jacobians of the
///   segment's end points, on the skeleton (two-way; equal and opposite, so linear momentum is
///   kept). Glue vertices are skipped (they move rigidly with their link: a glue vertex inside
///   another link's capsule is a skeleton-skeleton collision, out of scope).
/// * Skin self-collision: an outer-surface vertex closer than d_hat to an outer-surface triangle
///   that is not within `self_exclude_rings` rings of it gets E = k/2 (d_hat - d)^2 (point-
///   triangle distance). Candidate pairs come from a spatial-hash broad phase run once per step
///   at the step's start and predicted positions (pairs within d_hat + self_broad_margin_m at
///   either); the set, and so the Hessian's sparsity pattern, is fixed within the step (a pair
///   that is not a candidate feels no force in that step).
///
/// Hessians: the exact Hessian in the coordinates of the point and the primitive, projected to
/// PSD per pair; for capsules it is pulled back through the link point Jacobians (the second
/// derivatives of the forward kinematics, which multiply the small penalty force, are dropped).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "core/types.h"
#include "physics/multibody/data.h"
#include "physics/multibody/model.h"

namespace skinbot::physics::coupling {

/// A capsule fixed in a link: segment p0_L..p1_L (link frame, m) with radius radius_m (m, > 0).
struct CapsuleCollider {
  int link = -1;
  Vec3 p0_L = Vec3::Zero(), p1_L = Vec3::UnitX();
  double radius_m = 0.01;
};

struct SkinCollisionSettings {
  // ---- skin vs bracing capsules ----
  std::vector<CapsuleCollider> capsules;  ///< empty: no skin-bracing collision
  /// Skin vertices tested against the capsules (e.g. the inner surface); empty = every vertex.
  /// Glue vertices are always skipped.
  std::vector<int> capsule_vertices;
  double capsule_margin_m = 0.5e-3;        ///< >= 0: the force starts at d = r + margin
  double capsule_stiffness_n_per_m = 1e5;  ///< k > 0
  // ---- skin self-collision ----
  bool self_collision = false;  ///< default off (a broad phase per step and a pattern change)
  MatX3i self_faces;            ///< outer-surface triangles (skin vertex indices)
  double self_dhat_m = 1.5e-3;  ///< d_hat > 0
  double self_stiffness_n_per_m = 1e4;  ///< k > 0
  int self_exclude_rings = 2;           ///< >= 1: pairs within this many rings are skipped
  double self_broad_margin_m = 3e-3;    ///< >= 0: extra distance of the per-step candidates
};

/// Resolved vertex sets, ring neighbourhoods and the per-step self-collision candidates.
struct SkinCollisionData {
  std::vector<int> capsule_vertices;  ///< resolved, non-glue, ascending
  std::vector<int> self_vertices;     ///< vertices of self_faces, ascending
  /// Per skin vertex: the vertices within self_exclude_rings rings (sorted; empty off-surface).
  std::vector<std::vector<int>> near;
  std::vector<Eigen::Vector2i> self_pairs;  ///< this step's candidates (vertex, face), sorted
  /// Zero-valued lower-triangle pattern of every candidate pair's 4x4 vertex blocks (3 #V).
  Eigen::SparseMatrix<double> self_pattern;
  bool pattern_changed = false;  ///< set when self_pairs changed (the factorization re-analyzes)
};

/// What the penalty evaluation found (for the step report).
struct CollisionStats {
  int capsule_active = 0, self_active = 0;
  double capsule_depth_max_m = 0;  ///< max (r - d) over active vertices, >= 0: inside the capsule
  double self_gap_min_m = 0;       ///< min d over active self pairs (0 if none)
};

/// Where the derivatives are added (each may be null). H_xx must contain the diagonal 3x3
/// blocks of the capsule vertices and data.self_pattern (lower triangle written).
struct CollisionDerivatives {
  VecX* grad_x = nullptr;                       ///< 3 #V (N)
  VecX* grad_w = nullptr;                       ///< nv (N, N·m)
  Eigen::SparseMatrix<double>* H_xx = nullptr;  ///< 3 #V square, lower
  MatX* H_xw = nullptr;                         ///< 3 #V x nv
  MatX* H_ww = nullptr;                         ///< nv x nv
};

/// Resolves the vertex sets and ring neighbourhoods. glue_vertex: #V flags. Throws
/// Error(kBadInput) naming the capsule, vertex or face at fault.
SkinCollisionData makeSkinCollisionData(const SkinCollisionSettings& s, const multibody::Model& sk,
                                        int num_vertices, const std::vector<char>& glue_vertex);

/// Broad phase of one step: rebuilds data.self_pairs and data.self_pattern from the positions at
/// the step's start and the predictor (3 #V each, m); sets pattern_changed when they differ from
/// the last step's. No-op unless s.self_collision.
void updateSelfCollisionCandidates(const SkinCollisionSettings& s, SkinCollisionData& data,
                                   const Eigen::Ref<const VecX>& x_start,
                                   const Eigen::Ref<const VecX>& x_pred);

/// Total penalty energy (J) at skin positions x (3 #V, m) and the skeleton pose in mb
/// (forwardKinematics done), with derivatives added to `out` (w: the skeleton's tangent
/// coordinates at that pose, as linkJacobian).
double skinCollisionPenalty(const SkinCollisionSettings& s, const multibody::Model& sk,
                            const multibody::Data& mb, const SkinCollisionData& data,
                            const Eigen::Ref<const VecX>& x, const CollisionDerivatives& out,
                            CollisionStats* stats);

/// True when the settings ask for any collision term.
inline bool collisionsEnabled(const SkinCollisionSettings& s) {
  return !s.capsules.empty() || s.self_collision;
}

}  // namespace skinbot::physics::coupling
