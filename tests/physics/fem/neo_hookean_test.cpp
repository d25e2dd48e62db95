#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "core/error.h"
#include "physics/fem/neo_hookean.h"

using namespace skinbot;
using namespace skinbot::physics::fem;

namespace {

/// Random F = I + 0.4 * noise with det F > 0.3 (seeded).
Mat3 randomF(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (;;) {
    Mat3 F = Mat3::Identity();
    for (int i = 0; i < 9; ++i) F.data()[i] += 0.4 * u(rng);
    if (F.determinant() > 0.3) return F;
  }
}

NeoHookean testMaterial() {
  NeoHookeanMaterial m;
  m.youngs_modulus_pa = 1.0e5;
  m.poisson_ratio = 0.4;
  return NeoHookean(m.lame());
}

Mat3 rotation(double angle, const Vec3& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

}  // namespace

TEST(NeoHookeanMaterial, LameConversionAndValidation) {
  NeoHookeanMaterial m;
  m.youngs_modulus_pa = 1.0e5;
  m.poisson_ratio = 0.3;
  const LameParameters l = m.lame();
  EXPECT_NEAR(l.mu_pa, 1.0e5 / 2.6, 1e-9);
  EXPECT_NEAR(l.lambda_pa, 1.0e5 * 0.3 / (1.3 * 0.4), 1e-9);
  // Back-conversion: E = mu (3 lambda + 2 mu) / (lambda + mu), nu = lambda / (2 (lambda + mu)).
  EXPECT_NEAR(l.mu_pa * (3 * l.lambda_pa + 2 * l.mu_pa) / (l.lambda_pa + l.mu_pa), 1.0e5, 1e-6);
  EXPECT_NEAR(l.lambda_pa / (2 * (l.lambda_pa + l.mu_pa)), 0.3, 1e-12);

  auto expectBad = [](NeoHookeanMaterial bad, const std::string& field) {
    try {
      bad.validate("material 'belly'");
      FAIL() << "expected an error for " << field;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("belly"), std::string::npos) << e.what();
    }
  };
  NeoHookeanMaterial b = m;
  b.poisson_ratio = 0.5;
  expectBad(b, "poisson_ratio");
  b.poisson_ratio = -0.1;
  expectBad(b, "poisson_ratio");
  b = m;
  b.youngs_modulus_pa = 0.0;
  expectBad(b, "youngs_modulus_pa");
  b = m;
  b.density_kg_m3 = -1.0;
  expectBad(b, "density_kg_m3");
}

TEST(NeoHookean, FirstPiolaMatchesFiniteDifferencesOfEnergy) {
  const NeoHookean nh = testMaterial();
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Mat3 F = randomF(rng);
    const Mat3 P = nh.firstPiola(F);
    Mat3 P_fd;
    const double h = 1e-6;
    for (int i = 0; i < 9; ++i) {
      Mat3 Fp = F, Fm = F;
      Fp.data()[i] += h;
      Fm.data()[i] -= h;
      P_fd.data()[i] = (nh.energyDensity(Fp) - nh.energyDensity(Fm)) / (2 * h);
    }
    EXPECT_LT((P - P_fd).norm() / P.norm(), 1e-6) << "trial " << trial;
  }
}

TEST(NeoHookean, StressDerivativeMatchesFiniteDifferencesOfStress) {
  const NeoHookean nh = testMaterial();
  std::mt19937 rng(12);
  for (int trial = 0; trial < 20; ++trial) {
    const Mat3 F = randomF(rng);
    const Mat9 C = nh.firstPiolaDerivative(F);
    Mat9 C_fd;
    const double h = 1e-6;
    for (int k = 0; k < 9; ++k) {
      Mat3 Fp = F, Fm = F;
      Fp.data()[k] += h;
      Fm.data()[k] -= h;
      const Mat3 dP = (nh.firstPiola(Fp) - nh.firstPiola(Fm)) / (2 * h);
      C_fd.col(k) = Eigen::Map<const Vec9>(dP.data());
    }
    EXPECT_LT((C - C_fd).norm() / C.norm(), 1e-6) << "trial " << trial;
    EXPECT_LT((C - C.transpose()).norm(), 1e-9 * C.norm());
  }
}

TEST(NeoHookean, RestAndRotationsAreStressFree) {
  const NeoHookean nh = testMaterial();
  EXPECT_NEAR(nh.energyDensity(Mat3::Identity()), 0.0, 1e-12);
  EXPECT_LT(nh.firstPiola(Mat3::Identity()).norm(), 1e-9);
  for (double angle : {0.3, 1.2, 2.9}) {
    const Mat3 R = rotation(angle, Vec3(1.0, -2.0, 0.5));
    EXPECT_NEAR(nh.energyDensity(R), 0.0, 1e-9);
    EXPECT_LT(nh.firstPiola(R).norm(), 1e-9);
  }
  // Frame indifference: Psi(R F) = Psi(F), P(R F) = R P(F).
  std::mt19937 rng(13);
  const Mat3 F = randomF(rng), R = rotation(0.7, Vec3(0.2, 1.0, 0.4));
  EXPECT_NEAR(nh.energyDensity(R * F), nh.energyDensity(F), 1e-9 * nh.energyDensity(F));
  EXPECT_LT((nh.firstPiola(R * F) - R * nh.firstPiola(F)).norm(), 1e-9 * nh.firstPiola(F).norm());
}

TEST(NeoHookean, LinearizesToIsotropicLinearElasticity) {
  const NeoHookean nh = testMaterial();
  const double mu = nh.mu(), lambda = nh.lambda();
  const Mat9 C = nh.firstPiolaDerivative(Mat3::Identity());
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) {
        for (int l = 0; l < 3; ++l) {
          // Hooke tensor: mu (d_ik d_jl + d_il d_jk) + lambda d_ij d_kl, F(i,j) against F(k,l).
          const double hooke =
              mu * ((i == k && j == l) + (i == l && j == k)) + lambda * (i == j && k == l);
          EXPECT_NEAR(C(i + 3 * j, k + 3 * l), hooke, 1e-9 * mu);
        }
      }
    }
  }
}

TEST(NeoHookean, AnalyticEigensystemReconstructsAndProjects) {
  const NeoHookean nh = testMaterial();
  std::mt19937 rng(14);
  int indefinite = 0;
  for (int trial = 0; trial < 30; ++trial) {
    // Include strong compression, where dP/dF is indefinite.
    Mat3 F = randomF(rng);
    if (trial % 3 == 0) F *= 0.6;
    const Mat9 C = nh.firstPiolaDerivative(F);
    Eigen::SelfAdjointEigenSolver<Mat9> es(C);
    Vec9 analytic = nh.analyticEigenvalues(F);
    std::sort(analytic.data(), analytic.data() + 9);
    EXPECT_LT((analytic - es.eigenvalues()).norm(), 1e-8 * C.norm()) << "trial " << trial;
    if (es.eigenvalues()(0) < 0.0) ++indefinite;
    // Projection equals the numeric eigen-clamp of the 9 by 9 matrix, and is PSD.
    const Mat9 numeric = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).asDiagonal() *
                         es.eigenvectors().transpose();
    const Mat9 projected = nh.firstPiolaDerivativeProjected(F);
    EXPECT_LT((projected - numeric).norm(), 1e-8 * C.norm()) << "trial " << trial;
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<Mat9>(projected).eigenvalues()(0), -1e-9 * C.norm());
  }
  EXPECT_GT(indefinite, 0) << "no indefinite case exercised the clamp";
}

TEST(NeoHookean, CauchyAndVonMises) {
  NeoHookeanMaterial m;
  m.youngs_modulus_pa = 2.0e5;
  m.poisson_ratio = 0.3;
  const NeoHookean nh(m.lame());
  // Small uniaxial stretch with lateral contraction nu: uniaxial stress E eps.
  const double eps = 1e-6;
  const Mat3 F = Vec3(1 + eps, 1 - 0.3 * eps, 1 - 0.3 * eps).asDiagonal();
  const Mat3 sigma = cauchyStress(nh.firstPiola(F), F);
  EXPECT_NEAR(sigma(0, 0), 2.0e5 * eps, 1e-5 * 2.0e5 * eps);
  EXPECT_NEAR(sigma(1, 1), 0.0, 1e-5 * 2.0e5 * eps);
  EXPECT_NEAR(vonMises(sigma), std::abs(sigma(0, 0)), 1e-5 * 2.0e5 * eps);
  // Cauchy stress is symmetric for a general F.
  std::mt19937 rng(15);
  const Mat3 G = randomF(rng);
  const Mat3 s = nh.firstPiola(G) * G.transpose() / G.determinant();
  EXPECT_LT((s - s.transpose()).norm(), 1e-9 * s.norm());
  // von Mises: zero for hydrostatic stress, sqrt(3) tau for pure shear.
  EXPECT_NEAR(vonMises(5.0 * Mat3::Identity()), 0.0, 1e-12);
  Mat3 shear = Mat3::Zero();
  shear(0, 1) = shear(1, 0) = 2.0;
  EXPECT_NEAR(vonMises(shear), 2.0 * std::sqrt(3.0), 1e-12);
}

TEST(NeoHookean, InvertedDeformationIsRejected) {
  const NeoHookean nh = testMaterial();
  const Mat3 F = Vec3(1.0, 1.0, -0.5).asDiagonal();
  EXPECT_TRUE(std::isinf(nh.energyDensity(F)));
  try {
    (void)nh.firstPiola(F);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNumerical);
    EXPECT_NE(std::string(e.what()).find("det F"), std::string::npos);
  }
  EXPECT_THROW((void)nh.firstPiolaDerivative(F), Error);
}
