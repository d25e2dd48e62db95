#pragma once
/// The forward-mode automatic-differentiation scalar of skinbot's exact derivatives: Eigen's
/// AutoDiffScalar with a fixed-capacity derivative vector (no heap allocation per operation).
/// Include only from .cpp files that differentiate (it pulls in Eigen's unsupported AutoDiff).
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

namespace skinbot::physics::multibody {

/// Largest number of independent variables one AdScalar evaluation can carry.
inline constexpr int kMaxAdDerivatives = 128;

using AdDerivatives = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxAdDerivatives, 1>;
using AdScalar = Eigen::AutoDiffScalar<AdDerivatives>;

/// An independent variable: value `value`, derivative e_index of size `count`.
inline AdScalar adVariable(double value, int count, int index) {
  return AdScalar(value, count, index);
}

}  // namespace skinbot::physics::multibody
