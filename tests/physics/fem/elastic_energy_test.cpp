#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "core/error.h"
#include "mesh/tet_box.h"
#include "physics/fem/elastic_energy.h"

using namespace skinbot;
using namespace skinbot::physics::fem;

namespace {

NeoHookeanMaterial material(double E = 1.0e5, double nu = 0.4) {
  NeoHookeanMaterial m;
  m.youngs_modulus_pa = E;
  m.poisson_ratio = nu;
  m.density_kg_m3 = 1000.0;
  return m;
}

/// Rest positions plus seeded noise of relative size `amplitude` (of the cell size).
VecX perturbed(const ElasticEnergy& energy, double amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  VecX x = energy.restPositions();
  for (int i = 0; i < x.size(); ++i) x[i] += amplitude * u(rng);
  return x;
}

Eigen::MatrixXd fullHessian(const ElasticEnergy& energy, const VecX& x, HessianProjection p) {
  auto ws = energy.makeWorkspace();
  VecX g;
  Eigen::SparseMatrix<double> H = energy.hessianPattern().pattern();
  energy.evaluate(x, g, &H, p, ws);
  return Eigen::MatrixXd(Eigen::MatrixXd(H).selfadjointView<Eigen::Lower>());
}

VecX gradientAt(const ElasticEnergy& energy, const VecX& x) {
  auto ws = energy.makeWorkspace();
  VecX g;
  energy.evaluate(x, g, nullptr, HessianProjection::kNone, ws);
  return g;
}

}  // namespace

TEST(TetElasticEnergy, ElementGradientAndHessianMatchFiniteDifferences) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Mat43 X;
  X << 0, 0, 0, 0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.01;
  TetMesh tet{MatX3(X), MatX4i(1, 4)};
  tet.T << 0, 1, 2, 3;
  const TetElements el = precomputeTetElements(tet);
  const NeoHookean nh(material().lame());
  for (int trial = 0; trial < 10; ++trial) {
    Mat43 x = X;
    for (int i = 0; i < 12; ++i) x.data()[i] += 0.003 * u(rng);
    Vec12 g;
    Mat12 H;
    const double e =
        tetElasticEnergy(nh, el.grad_N[0], el.rest_volume(0), x, &g, &H, HessianProjection::kNone);
    ASSERT_TRUE(std::isfinite(e));
    Vec12 g_fd;
    Mat12 H_fd;
    const double h = 1e-8;  // 1e-6 of the 1 cm edge
    for (int k = 0; k < 12; ++k) {
      // x is 4 by 3 column-major; dof 3a + i is x(a, i).
      Mat43 xp = x, xm = x;
      xp(k / 3, k % 3) += h;
      xm(k / 3, k % 3) -= h;
      Vec12 gp, gm;
      const double ep = tetElasticEnergy(nh, el.grad_N[0], el.rest_volume(0), xp, &gp, nullptr,
                                         HessianProjection::kNone);
      const double em = tetElasticEnergy(nh, el.grad_N[0], el.rest_volume(0), xm, &gm, nullptr,
                                         HessianProjection::kNone);
      g_fd(k) = (ep - em) / (2 * h);
      H_fd.col(k) = (gp - gm) / (2 * h);
    }
    EXPECT_LT((g - g_fd).norm() / g.norm(), 1e-6) << "trial " << trial;
    EXPECT_LT((H - H_fd).norm() / H.norm(), 1e-6) << "trial " << trial;
    // dFdxMatrix is the derivative of vec(F) with respect to the vertex-major dofs.
    const Mat912 B = dFdxMatrix(el.grad_N[0]);
    const Eigen::Matrix<double, 4, 3, Eigen::RowMajor> xr = x;
    const Mat3 F = deformationGradient(x, el.grad_N[0]);
    EXPECT_LT((B * Eigen::Map<const Vec12>(xr.data()) - Eigen::Map<const Vec9>(F.data())).norm(),
              1e-12);
  }
}

TEST(ElasticEnergy, TotalEnergyGradientHessianMatchFiniteDifferences) {
  const TetMesh box = mesh::makeTetBox(Vec3(0, 0, 0), Vec3(0.02, 0.01, 0.01), 2, 1, 1);
  const ElasticEnergy energy(box, {material()}, {});
  const VecX x = perturbed(energy, 1.5e-3, 22);
  auto ws = energy.makeWorkspace();
  VecX g;
  Eigen::SparseMatrix<double> H = energy.hessianPattern().pattern();
  const double e = energy.evaluate(x, g, &H, HessianProjection::kNone, ws);
  EXPECT_DOUBLE_EQ(e, energy.value(x));
  const Eigen::MatrixXd Hf = Eigen::MatrixXd(H).selfadjointView<Eigen::Lower>();
  VecX g_fd(x.size());
  Eigen::MatrixXd H_fd(x.size(), x.size());
  const double h = 1e-8;
  for (int k = 0; k < x.size(); ++k) {
    VecX xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    g_fd[k] = (energy.value(xp) - energy.value(xm)) / (2 * h);
    H_fd.col(k) = (gradientAt(energy, xp) - gradientAt(energy, xm)) / (2 * h);
  }
  EXPECT_LT((g - g_fd).norm() / g.norm(), 1e-6);
  EXPECT_LT((Hf - H_fd).norm() / Hf.norm(), 1e-6);
}

TEST(ElasticEnergy, RestAndRigidMotionsHaveZeroEnergyAndForce) {
  const TetMesh box = mesh::makeTetBox(Vec3(0, 0, 0), Vec3(0.03, 0.02, 0.01), 3, 2, 1);
  const ElasticEnergy energy(box, {material()}, {});
  const VecX x0 = energy.restPositions();
  const double force_scale = 1.0e5 * 0.01 * 0.01;  // E times a cell face area (N)
  EXPECT_NEAR(energy.value(x0), 0.0, 1e-15);
  EXPECT_LT(gradientAt(energy, x0).lpNorm<Eigen::Infinity>(), 1e-12 * force_scale);
  const Mat3 R = Eigen::AngleAxisd(1.1, Vec3(0.3, -1.0, 0.6).normalized()).toRotationMatrix();
  const Vec3 t(0.4, -1.2, 2.0);
  VecX x = x0;
  for (int v = 0; v < energy.numVertices(); ++v) x.segment<3>(3 * v) = R * x0.segment<3>(3 * v) + t;
  EXPECT_NEAR(energy.value(x), 0.0, 1e-12 * force_scale * 0.01);
  EXPECT_LT(gradientAt(energy, x).lpNorm<Eigen::Infinity>(), 1e-9 * force_scale);
}

TEST(ElasticEnergy, RestHessianHasTheSixRigidModesAsNullSpace) {
  const TetMesh box =
      mesh::makeTetBox(Vec3(0, 0, 0), Vec3(0.03, 0.02, 0.02), 3, 2, 2, mesh::CubeSplit::kFiveTets);
  const ElasticEnergy energy(box, {material()}, {});
  for (auto p : {HessianProjection::kNone, HessianProjection::kAnalyticEigen,
                 HessianProjection::kElementEigen}) {
    const Eigen::MatrixXd H = fullHessian(energy, energy.restPositions(), p);
    const VecX ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H).eigenvalues();
    const double top = ev.maxCoeff();
    for (int k = 0; k < 6; ++k) EXPECT_LT(std::abs(ev(k)), 1e-10 * top) << "mode " << k;
    EXPECT_GT(ev(6), 1e-4 * top) << "a seventh zero mode: the mesh is not rigid";
  }
}

TEST(ElasticEnergy, ProjectedHessiansArePositiveSemidefinite) {
  const TetMesh box = mesh::makeTetBox(Vec3(0, 0, 0), Vec3(0.02, 0.02, 0.02), 2, 2, 2);
  const ElasticEnergy energy(box, {material(1.0e5, 0.45)}, {});
  // Strong random deformation plus a uniform compression: the exact Hessian is indefinite.
  VecX x = perturbed(energy, 3e-3, 23);
  x *= 0.7;
  const Eigen::MatrixXd Hn = fullHessian(energy, x, HessianProjection::kNone);
  const double top = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Hn).eigenvalues().maxCoeff();
  EXPECT_LT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Hn).eigenvalues()(0), -1e-6 * top)
      << "test state should make the exact Hessian indefinite";
  for (auto p : {HessianProjection::kAnalyticEigen, HessianProjection::kElementEigen}) {
    const Eigen::MatrixXd H = fullHessian(energy, x, p);
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H).eigenvalues()(0), -1e-10 * top);
  }
}

TEST(ElasticEnergy, PerRegionMaterialsUnderAffineDeformation) {
  // Box [0,2]x[0,1]x[0,1] cm: tets with centroid x > 1 cm are a "belly" at 15% of E.
  const TetMesh box = mesh::makeTetBox(Vec3(0, 0, 0), Vec3(0.02, 0.01, 0.01), 4, 2, 2);
  std::vector<int> ids(box.numTets());
  for (int t = 0; t < box.numTets(); ++t) {
    double cx = 0;
    for (int a = 0; a < 4; ++a) cx += 0.25 * box.V(box.T(t, a), 0);
    ids[t] = cx > 0.01 ? 1 : 0;
  }
  const NeoHookeanMaterial body = material(2.0e5, 0.45);
  NeoHookeanMaterial belly = body;
  belly.youngs_modulus_pa *= 0.15;
  const ElasticEnergy energy(box, {body, belly}, ids);
  Mat3 F;
  F << 1.1, 0.05, 0.0, -0.02, 0.95, 0.03, 0.01, 0.0, 1.02;
  VecX x = energy.restPositions();
  for (int v = 0; v < energy.numVertices(); ++v) x.segment<3>(3 * v) = F * x.segment<3>(3 * v);
  const double half_volume = 0.01 * 0.01 * 0.01;
  const double expected = half_volume * (NeoHookean(body.lame()).energyDensity(F) +
                                         NeoHookean(belly.lame()).energyDensity(F));
  EXPECT_NEAR(energy.value(x), expected, 1e-10 * expected);
}

TEST(ElasticEnergy, ThreadsGiveBitwiseIdenticalResultsAndAssembleInPlace) {
  const TetMesh box = mesh::makeTetBox(Vec3(0, 0, 0), Vec3(0.08, 0.08, 0.08), 8, 8, 8);
  ASSERT_GE(box.numTets(), 2048);
  const ElasticEnergy one(box, {material()}, {}, 1);
  const ElasticEnergy two(box, {material()}, {}, 2);
  const VecX x = perturbed(one, 1e-3, 24);
  auto ws1 = one.makeWorkspace();
  auto ws2 = two.makeWorkspace();
  VecX g1, g2;
  Eigen::SparseMatrix<double> H1 = one.hessianPattern().pattern();
  Eigen::SparseMatrix<double> H2 = two.hessianPattern().pattern();
  const double* values_before = H2.valuePtr();
  const double e1 = one.evaluate(x, g1, &H1, HessianProjection::kAnalyticEigen, ws1);
  const double e2 = two.evaluate(x, g2, &H2, HessianProjection::kAnalyticEigen, ws2);
  EXPECT_EQ(e1, e2);
  EXPECT_EQ(one.value(x), two.value(x));
  EXPECT_TRUE((g1.array() == g2.array()).all());
  for (int k = 0; k < H1.nonZeros(); ++k) ASSERT_EQ(H1.valuePtr()[k], H2.valuePtr()[k]);
  // Re-assembly writes into the same storage.
  two.evaluate(x, g2, &H2, HessianProjection::kAnalyticEigen, ws2);
  EXPECT_EQ(H2.valuePtr(), values_before);
  // The pattern is the lower triangle.
  for (int j = 0; j < H2.outerSize(); ++j) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(H2, j); it; ++it) ASSERT_GE(it.row(), j);
  }
}

TEST(ElasticEnergy, ErrorsNameTheTet) {
  TetMesh box = mesh::makeTetBox(Vec3(0, 0, 0), Vec3(0.02, 0.01, 0.01), 2, 1, 1);
  // Inverted rest tet.
  TetMesh bad = box;
  std::swap(bad.T(3, 1), bad.T(3, 2));
  try {
    ElasticEnergy e(bad, {material()}, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    EXPECT_NE(std::string(e.what()).find("tet 3 "), std::string::npos) << e.what();
  }
  // Degenerate (flat) rest tet.
  bad = box;
  const int v = bad.T(5, 3);
  bad.V.row(v) = bad.V.row(bad.T(5, 0));
  EXPECT_THROW(ElasticEnergy(bad, {material()}, {}), Error);
  // Material id out of range.
  std::vector<int> ids(box.numTets(), 0);
  ids[7] = 2;
  try {
    ElasticEnergy e(box, {material(), material()}, ids);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("tet 7"), std::string::npos) << e.what();
  }
  // An inverted deformed state: infinite energy, and evaluate() names the tet.
  const ElasticEnergy energy(box, {material()}, {});
  VecX x = energy.restPositions();
  const int t = 4;
  // Reflect vertex 0 of tet t through the plane of its other three vertices.
  const Vec3 p1 = x.segment<3>(3 * box.T(t, 1)), p2 = x.segment<3>(3 * box.T(t, 2)),
             p3 = x.segment<3>(3 * box.T(t, 3));
  const Vec3 n = (p2 - p1).cross(p3 - p1).normalized();
  const Vec3 p0 = x.segment<3>(3 * box.T(t, 0));
  x.segment<3>(3 * box.T(t, 0)) = p0 - 2.0 * (p0 - p1).dot(n) * n;
  EXPECT_TRUE(std::isinf(energy.value(x)));
  auto ws = energy.makeWorkspace();
  VecX g;
  try {
    energy.evaluate(x, g, nullptr, HessianProjection::kNone, ws);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNumerical);
    EXPECT_NE(std::string(e.what()).find("tet "), std::string::npos) << e.what();
  }
}
