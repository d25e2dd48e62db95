#pragma once
/// In-place L^T D L factorization of a joint-space mass matrix exploiting the tree sparsity
/// (Featherstone's LTDL, as MuJoCo's mj_factorM): no fill-in, no pivoting, no allocation.
#include <Eigen/Core>
#include <vector>

#include "core/types.h"

namespace skinbot::physics::multibody {

/// Factors H = L^T D L in place, L unit lower triangular with L(k, i) != 0 only for i an
/// ancestor of k (dof_parent chain), D diagonal. On return H(k, k) = D(k, k) and H(k, i), i an
/// ancestor of k, holds L(k, i); the rest of H is untouched (the strict upper triangle is not
/// read). Requires H(i, j) = 0 unless i, j are on one root path, which holds for every
/// joint-space inertia matrix.
///   dof_parent  nv parent indices (parent < child, -1 for none; Data::dof_parent)
///   H           nv x nv symmetric positive definite (its lower triangle is read)
/// Throws Error(kNumerical) naming the dof when a pivot is not positive and finite.
void factorTreeLdlt(const std::vector<int>& dof_parent, Eigen::Ref<MatX> H);

/// Solves H x = b in place (x holds b on entry) with the factor from factorTreeLdlt.
void solveTreeLdlt(const std::vector<int>& dof_parent, const Eigen::Ref<const MatX>& LD,
                   Eigen::Ref<VecX> x);

}  // namespace skinbot::physics::multibody
