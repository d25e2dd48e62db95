#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "core/error.h"
#include "mesh/tet_box.h"
#include "physics/fem/fem_model.h"
#include "physics/fem/mass.h"

using namespace skinbot;
using namespace skinbot::physics::fem;

namespace {

TetMesh testBox() {
  return mesh::makeTetBox(Vec3(0, 0, 0), Vec3(0.04, 0.02, 0.01), 4, 2, 1,
                          mesh::CubeSplit::kFiveTets);
}

VecX twoDensities(const TetMesh& m) {
  VecX rho(m.numTets());
  for (int t = 0; t < m.numTets(); ++t) rho(t) = (t % 3 == 0) ? 1200.0 : 800.0;
  return rho;
}

double totalMass(const TetMesh& m, const VecX& rho) {
  const VecX vol = precomputeTetElements(m).rest_volume;
  return rho.dot(vol);
}

}  // namespace

TEST(Mass, ConsistentMassSumsToTotalMassAndLumpedIsItsRowSums) {
  const TetMesh m = testBox();
  const VecX rho = twoDensities(m);
  const double total = totalMass(m, rho);
  const Eigen::MatrixXd Mc = consistentMassMatrix(m, rho);
  const VecX lumped = lumpedVertexMass(m, rho);
  // Each of the three coordinate blocks carries the whole mass.
  EXPECT_NEAR(Mc.sum() / 3.0, total, 1e-12 * total);
  EXPECT_NEAR(lumped.sum(), total, 1e-12 * total);
  const VecX rows = Mc.rowwise().sum();
  for (int v = 0; v < m.numVertices(); ++v) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(rows(3 * v + c), lumped(v), 1e-12 * total);
  }
  const Eigen::MatrixXd Ml = lumpedMassMatrix(m, rho);
  EXPECT_TRUE(Ml.isDiagonal());
  EXPECT_LT((Ml.rowwise().sum() - rows).norm(), 1e-12 * total);
  // Symmetric positive definite, and a uniform velocity has the same kinetic energy either way.
  EXPECT_LT((Mc - Mc.transpose()).norm(), 1e-15);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Mc).eigenvalues()(0), 0.0);
  VecX u(3 * m.numVertices());
  for (int v = 0; v < m.numVertices(); ++v) u.segment<3>(3 * v) = Vec3(0.3, -1.0, 2.0);
  EXPECT_NEAR(u.dot(Mc * u), u.dot(Ml * u), 1e-12 * total);
  EXPECT_NEAR(0.5 * u.dot(Mc * u), 0.5 * total * Vec3(0.3, -1.0, 2.0).squaredNorm(), 1e-12);
}

TEST(Mass, ModelMassOnThePatternEqualsTheMassMatrices) {
  const TetMesh m = testBox();
  NeoHookeanMaterial a, b;
  a.density_kg_m3 = 1200.0;
  b.density_kg_m3 = 800.0;
  std::vector<int> ids(m.numTets());
  for (int t = 0; t < m.numTets(); ++t) ids[t] = (t % 3 == 0) ? 0 : 1;
  const VecX rho = twoDensities(m);
  for (auto type : {MassType::kLumped, MassType::kConsistent}) {
    FemModelOptions o;
    o.mass_type = type;
    const FemModel model = makeFemModel(m, {a, b}, ids, o);
    Eigen::SparseMatrix<double> M = model.elastic.hessianPattern().pattern();
    std::copy(model.mass_values.begin(), model.mass_values.end(), M.valuePtr());
    const Eigen::MatrixXd Mfull = Eigen::MatrixXd(M).selfadjointView<Eigen::Lower>();
    const Eigen::MatrixXd expected = type == MassType::kLumped
                                         ? Eigen::MatrixXd(lumpedMassMatrix(m, rho))
                                         : Eigen::MatrixXd(consistentMassMatrix(m, rho));
    EXPECT_LT((Mfull - expected).norm(), 1e-15 * m.numVertices());
    EXPECT_NEAR(model.total_mass_kg, totalMass(m, rho), 1e-15);
    // Gravity force is M g (row sums times g).
    EXPECT_NEAR(model.gravity_force_W.sum(), -9.81 * model.total_mass_kg, 1e-12);
  }
}

TEST(Mass, RejectsBadDensities) {
  const TetMesh m = testBox();
  VecX rho = VecX::Constant(m.numTets(), 1000.0);
  rho(2) = 0.0;
  try {
    (void)lumpedVertexMass(m, rho);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("tet 2"), std::string::npos);
  }
  EXPECT_THROW((void)consistentMassMatrix(m, VecX::Ones(3)), Error);
}
