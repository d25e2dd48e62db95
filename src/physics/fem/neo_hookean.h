#pragma once
/// Compressible neo-Hookean material (Bonet & Wood form) and its stress measures.
///
///   Psi(F) = mu/2 (I1 - 3) - mu log J + lambda/2 (log J)^2,   I1 = tr(F^T F), J = det F
///   P(F)   = mu (F - F^-T) + lambda log(J) F^-T                 (first Piola-Kirchhoff, Pa)
///   dP/dF  = 9 by 9, acting on vec(F) in column-major order: index (i + 3 j) for F(i, j)
///
/// At F = I it linearizes to isotropic linear elasticity with Lamé parameters (mu, lambda).
/// Psi is +infinity for J <= 0 (an inverted element); P and dP/dF require J > 0.
#include <Eigen/Core>
#include <string>

#include "core/types.h"

namespace skinbot::physics::fem {

using Mat9 = Eigen::Matrix<double, 9, 9>;
using Vec9 = Eigen::Matrix<double, 9, 1>;

/// Lamé parameters (Pa).
struct LameParameters {
  double mu_pa = 0.0;      ///< shear modulus, > 0
  double lambda_pa = 0.0;  ///< first Lamé parameter, >= 0 for 0 <= nu < 0.5
};

/// An isotropic elastic material as the design and config files specify it.
struct NeoHookeanMaterial {
  /// Young's modulus E (Pa), > 0. Default 2e5 Pa (a soft silicone / TPU-foam skin).
  double youngs_modulus_pa = 2.0e5;
  /// Poisson ratio nu, 0 <= nu < 0.5 (0.5 is incompressible and not representable). Default 0.45.
  double poisson_ratio = 0.45;
  /// Mass density (kg/m^3), > 0. Default 1100 kg/m^3.
  double density_kg_m3 = 1100.0;

  /// Throws Error(kBadInput) naming `where` (e.g. "material 'belly'") and the offending field if
  /// a value is outside its range or not finite.
  void validate(const std::string& where = "material") const;
  /// mu = E / (2 (1 + nu)), lambda = E nu / ((1 + nu)(1 - 2 nu)). Validates first.
  [[nodiscard]] LameParameters lame() const;
};

/// Which positive semi-definite approximation of dP/dF (or of the element Hessian) to use.
enum class HessianProjection {
  kNone,           ///< exact Hessian (may be indefinite under compression or large strain)
  kAnalyticEigen,  ///< clamp the neo-Hookean analytic eigensystem of dP/dF at 0 (default)
  kElementEigen,   ///< numeric eigen-decomposition of each 12 by 12 element Hessian, clamped at 0
};

/// The neo-Hookean energy density as a small object: value, gradient (P) and Hessian (dP/dF).
class NeoHookean {
 public:
  explicit NeoHookean(const LameParameters& lame) : mu_(lame.mu_pa), lambda_(lame.lambda_pa) {}

  /// Psi(F) (J/m^3); +infinity if det F <= 0.
  [[nodiscard]] double energyDensity(const Mat3& F) const;
  /// First Piola-Kirchhoff stress P = dPsi/dF (Pa). Precondition det F > 0 (throws kNumerical).
  [[nodiscard]] Mat3 firstPiola(const Mat3& F) const;
  /// dP/dF (Pa), 9 by 9 on column-major vec(F). Precondition det F > 0 (throws kNumerical).
  [[nodiscard]] Mat9 firstPiolaDerivative(const Mat3& F) const;
  /// The positive semi-definite projection of dP/dF from its analytic eigensystem (Smith et al.
  /// 2019: three scaling modes from a 3 by 3 block in the singular values, three twist and three
  /// flip modes in closed form), negative eigenvalues set to 0. Precondition det F > 0.
  [[nodiscard]] Mat9 firstPiolaDerivativeProjected(const Mat3& F) const;
  /// The nine eigenvalues of dP/dF from the analytic eigensystem (unclamped, unsorted), for tests.
  [[nodiscard]] Vec9 analyticEigenvalues(const Mat3& F) const;

  [[nodiscard]] double mu() const { return mu_; }
  [[nodiscard]] double lambda() const { return lambda_; }

 private:
  double mu_;
  double lambda_;
};

/// Cauchy (true) stress sigma = P F^T / J (Pa), symmetric.
///   P  first Piola-Kirchhoff stress (Pa);  F  deformation gradient, det F > 0
[[nodiscard]] Mat3 cauchyStress(const Mat3& P, const Mat3& F);

/// von Mises equivalent stress of a (symmetric) stress tensor (Pa):
/// sqrt(((s11-s22)^2 + (s22-s33)^2 + (s33-s11)^2)/2 + 3 (s12^2 + s23^2 + s31^2)).
[[nodiscard]] double vonMises(const Mat3& sigma);

}  // namespace skinbot::physics::fem
