#include "physics/fem/neo_hookean.h"

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <cmath>
#include <limits>

#include "core/error.h"

// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's fixed-size JacobiSVD.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace skinbot::physics::fem {
namespace {

void requirePositiveDeterminant(double J, const char* what) {
  if (!(J > 0.0) || !std::isfinite(J)) {
    throwNumerical(std::string("NeoHookean::") + what +
                   ": deformation gradient has det F = " + std::to_string(J) +
                   " (an inverted or degenerate element); det F > 0 is required");
  }
}

/// j - log(1 + j) without cancellation for small |j| (series), j > -1.
double xMinusLog1p(double j) {
  if (std::abs(j) >= 0.1) return j - std::log1p(j);
  // sum_{k >= 2} (-1)^k j^k / k; 24 terms reach double precision for |j| < 0.1.
  double term = j * j, sum = 0.0;
  for (int k = 2; k < 26; ++k) {
    sum += ((k % 2 == 0) ? term : -term) / k;
    term *= j;
  }
  return sum;
}

/// Column-major vec index of F(i, j).
constexpr int vecIndex(int i, int j) { return i + 3 * j; }

/// Rotation-variant SVD F = U diag(s) V^T with det U = det V = +1 (s may then carry the sign
/// of det F in s(2); here det F > 0 so all of s are positive).
void rotationSvd(const Mat3& F, Mat3& U, Vec3& s, Mat3& V) {
  Eigen::JacobiSVD<Mat3> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
  U = svd.matrixU();
  V = svd.matrixV();
  s = svd.singularValues();
  if (U.determinant() < 0.0) {
    U.col(2) *= -1.0;
    s(2) *= -1.0;
  }
  if (V.determinant() < 0.0) {
    V.col(2) *= -1.0;
    s(2) *= -1.0;
  }
}

/// The nine eigenpairs of dP/dF: eigenvalues and unit eigenvectors in vec(F) space.
void analyticEigensystem(double mu, double lambda, const Mat3& F, Vec9& values,
                         Eigen::Matrix<double, 9, 9>& vectors) {
  Mat3 U, V;
  Vec3 s;
  rotationSvd(F, U, s, V);
  const double logJ = std::log(s(0) * s(1) * s(2));
  const double c = mu - lambda * logJ;
  // Scaling modes: Hessian of Psi in the singular values.
  Mat3 Hs;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      Hs(i, j) = (i == j) ? mu + (c + lambda) / (s(i) * s(i)) : lambda / (s(i) * s(j));
    }
  }
  Eigen::SelfAdjointEigenSolver<Mat3> es(Hs);
  for (int k = 0; k < 3; ++k) {
    const Mat3 Q = U * es.eigenvectors().col(k).asDiagonal() * V.transpose();
    values(k) = es.eigenvalues()(k);
    vectors.col(k) = Eigen::Map<const Vec9>(Q.data());
  }
  // Twist (antisymmetric) and flip (symmetric) modes of each singular-value pair.
  const int pairs[3][2] = {{0, 1}, {1, 2}, {0, 2}};
  const double inv_sqrt2 = 1.0 / std::sqrt(2.0);
  for (int p = 0; p < 3; ++p) {
    const int i = pairs[p][0], j = pairs[p][1];
    const double ss = s(i) * s(j);
    Mat3 Dt = Mat3::Zero(), Df = Mat3::Zero();
    Dt(i, j) = inv_sqrt2;
    Dt(j, i) = -inv_sqrt2;
    Df(i, j) = inv_sqrt2;
    Df(j, i) = inv_sqrt2;
    const Mat3 Qt = U * Dt * V.transpose();
    const Mat3 Qf = U * Df * V.transpose();
    values(3 + p) = mu - c / ss;  // (psi_i + psi_j) / (s_i + s_j)
    values(6 + p) = mu + c / ss;  // (psi_i - psi_j) / (s_i - s_j)
    vectors.col(3 + p) = Eigen::Map<const Vec9>(Qt.data());
    vectors.col(6 + p) = Eigen::Map<const Vec9>(Qf.data());
  }
}

}  // namespace

void NeoHookeanMaterial::validate(const std::string& where) const {
  if (!(youngs_modulus_pa > 0.0) || !std::isfinite(youngs_modulus_pa)) {
    throwBadInput(where + ": youngs_modulus_pa = " + std::to_string(youngs_modulus_pa) +
                  ", expected a finite value > 0 (Pa)");
  }
  if (!(poisson_ratio >= 0.0 && poisson_ratio < 0.5)) {
    throwBadInput(where + ": poisson_ratio = " + std::to_string(poisson_ratio) +
                  ", expected 0 <= poisson_ratio < 0.5");
  }
  if (!(density_kg_m3 > 0.0) || !std::isfinite(density_kg_m3)) {
    throwBadInput(where + ": density_kg_m3 = " + std::to_string(density_kg_m3) +
                  ", expected a finite value > 0 (kg/m^3)");
  }
}

LameParameters NeoHookeanMaterial::lame() const {
  validate();
  const double E = youngs_modulus_pa, nu = poisson_ratio;
  return {E / (2.0 * (1.0 + nu)), E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))};
}

double NeoHookean::energyDensity(const Mat3& F) const {
  // Evaluated in D = F - I without the cancellations of the textbook form (I1 - 3 and
  // -log J are each O(|D|) while Psi is O(|D|^2)), so a line search can resolve energy changes
  // far below mu * 1e-16:
  //   det F = 1 + j,  j = tr D + c2 + c3  (c2, c3: second and third invariants of D)
  //   Psi = mu (|D|^2 / 2 - c2 - c3 + (j - log(1 + j))) + lambda / 2 log(1 + j)^2
  const Mat3 D = F - Mat3::Identity();
  const double tr = D.trace();
  const double c2 = 0.5 * (tr * tr - (D * D).trace());
  const double c3 = D.determinant();
  const double j = tr + c2 + c3;
  if (!(j > -1.0)) return std::numeric_limits<double>::infinity();
  const double logJ = std::log1p(j);
  return mu_ * (0.5 * D.squaredNorm() - c2 - c3 + xMinusLog1p(j)) + 0.5 * lambda_ * logJ * logJ;
}

Mat3 NeoHookean::firstPiola(const Mat3& F) const {
  const double J = F.determinant();
  requirePositiveDeterminant(J, "firstPiola");
  const Mat3 FinvT = F.inverse().transpose();
  return mu_ * (F - FinvT) + lambda_ * std::log(J) * FinvT;
}

Mat9 NeoHookean::firstPiolaDerivative(const Mat3& F) const {
  const double J = F.determinant();
  requirePositiveDeterminant(J, "firstPiolaDerivative");
  const Mat3 G = F.inverse().transpose();
  const double c = mu_ - lambda_ * std::log(J);
  // dP_ij/dF_lk = mu d_il d_jk + (mu - lambda log J) G_ik G_lj + lambda G_ij G_lk
  Mat9 H;
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) {
      for (int k = 0; k < 3; ++k) {
        for (int l = 0; l < 3; ++l) {
          double v = c * G(i, k) * G(l, j) + lambda_ * G(i, j) * G(l, k);
          if (i == l && j == k) v += mu_;
          H(vecIndex(i, j), vecIndex(l, k)) = v;
        }
      }
    }
  }
  return H;
}

Vec9 NeoHookean::analyticEigenvalues(const Mat3& F) const {
  requirePositiveDeterminant(F.determinant(), "analyticEigenvalues");
  Vec9 values;
  Mat9 vectors;
  analyticEigensystem(mu_, lambda_, F, values, vectors);
  return values;
}

Mat9 NeoHookean::firstPiolaDerivativeProjected(const Mat3& F) const {
  requirePositiveDeterminant(F.determinant(), "firstPiolaDerivativeProjected");
  Vec9 values;
  Mat9 vectors;
  analyticEigensystem(mu_, lambda_, F, values, vectors);
  Mat9 H = Mat9::Zero();
  for (int k = 0; k < 9; ++k) {
    if (values(k) > 0.0) H.noalias() += values(k) * vectors.col(k) * vectors.col(k).transpose();
  }
  return H;
}

Mat3 cauchyStress(const Mat3& P, const Mat3& F) {
  const double J = F.determinant();
  if (!(J > 0.0)) {
    throwNumerical("cauchyStress: det F = " + std::to_string(J) + ", expected > 0");
  }
  const Mat3 sigma = P * F.transpose() / J;
  return 0.5 * (sigma + sigma.transpose());  // symmetric up to round-off; symmetrize
}

double vonMises(const Mat3& s) {
  const double d01 = s(0, 0) - s(1, 1), d12 = s(1, 1) - s(2, 2), d20 = s(2, 2) - s(0, 0);
  const double sh = s(0, 1) * s(0, 1) + s(1, 2) * s(1, 2) + s(2, 0) * s(2, 0);
  return std::sqrt(0.5 * (d01 * d01 + d12 * d12 + d20 * d20) + 3.0 * sh);
}

}  // namespace skinbot::physics::fem
