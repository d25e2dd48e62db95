#include "physics/multibody/tree_ldlt.h"

#include <cmath>
#include <string>

#include "core/error.h"
#include "physics/multibody/spatial.h"

namespace skinbot::physics::multibody {

void factorTreeLdlt(const std::vector<int>& dof_parent, Eigen::Ref<MatX> H) {
  const int n = static_cast<int>(dof_parent.size());
  spatial::checkSize("factorTreeLdlt", "H (rows)", H.rows(), n);
  spatial::checkSize("factorTreeLdlt", "H (cols)", H.cols(), n);
  for (int k = n - 1; k >= 0; --k) {
    const double d = H(k, k);
    if (!(d > 0) || !std::isfinite(d)) {
      throwNumerical("multibody::factorTreeLdlt: pivot " + std::to_string(d) + " at dof " +
                     std::to_string(k) +
                     " is not positive (the mass matrix is not positive definite)");
    }
    for (int i = dof_parent[k]; i >= 0; i = dof_parent[i]) {
      const double a = H(k, i) / d;
      for (int j = i; j >= 0; j = dof_parent[j]) H(i, j) -= H(k, j) * a;
      H(k, i) = a;
    }
  }
}

void solveTreeLdlt(const std::vector<int>& dof_parent, const Eigen::Ref<const MatX>& LD,
                   Eigen::Ref<VecX> x) {
  const int n = static_cast<int>(dof_parent.size());
  spatial::checkSize("solveTreeLdlt", "x", x.size(), n);
  // L^T y = b: leaves to root.
  for (int k = n - 1; k >= 0; --k) {
    for (int i = dof_parent[k]; i >= 0; i = dof_parent[i]) x(i) -= LD(k, i) * x(k);
  }
  for (int k = 0; k < n; ++k) x(k) /= LD(k, k);
  // L x = z: root to leaves.
  for (int k = 0; k < n; ++k) {
    for (int i = dof_parent[k]; i >= 0; i = dof_parent[i]) x(k) -= LD(k, i) * x(i);
  }
}

}  // namespace skinbot::physics::multibody
