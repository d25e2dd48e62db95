#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <random>
#include <vector>

#include "core/error.h"
#include "physics/linalg/sparse_cholesky.h"

using namespace skinbot;
using skinbot::physics::linalg::SparseCholesky;
using skinbot::physics::linalg::SparseCholeskyOptions;

namespace {

/// A random sparse SPD matrix R^T R + shift I (full symmetric storage), seeded.
Eigen::SparseMatrix<double> randomSpd(int n, int per_column, unsigned seed, double shift = 0.5) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> row(0, n - 1);
  std::uniform_real_distribution<double> val(-1.0, 1.0);
  std::vector<Eigen::Triplet<double>> trip;
  for (int j = 0; j < n; ++j) {
    trip.emplace_back(j, j, 1.0 + val(rng));
    for (int k = 0; k < per_column; ++k) trip.emplace_back(row(rng), j, val(rng));
  }
  Eigen::SparseMatrix<double> R(n, n);
  R.setFromTriplets(trip.begin(), trip.end());
  Eigen::SparseMatrix<double> A = Eigen::SparseMatrix<double>(R.transpose()) * R;
  Eigen::SparseMatrix<double> I(n, n);
  I.setIdentity();
  A += shift * I;
  A.makeCompressed();
  return A;
}

Eigen::SparseMatrix<double> lowerOf(const Eigen::SparseMatrix<double>& A) {
  Eigen::SparseMatrix<double> L = A.triangularView<Eigen::Lower>();
  L.makeCompressed();
  return L;
}

}  // namespace

TEST(SparseCholesky, SolveMatchesDenseLdlt) {
  const Eigen::SparseMatrix<double> A = randomSpd(300, 3, 1);
  Eigen::MatrixXd B = Eigen::MatrixXd::Random(300, 4);
  SparseCholesky chol;
  chol.analyze(A);
  chol.factorize(A);
  ASSERT_TRUE(chol.ok());
  EXPECT_TRUE(chol.isSupernodal());
  EXPECT_GT(chol.factorNonZeros(), 0.0);
  const Eigen::MatrixXd X = chol.solve(B);
  const Eigen::MatrixXd Xd = Eigen::MatrixXd(A).ldlt().solve(B);
  EXPECT_LT((X - Xd).norm() / Xd.norm(), 1e-10);
  EXPECT_LT((Eigen::MatrixXd(A) * X - B).norm() / B.norm(), 1e-10);
}

TEST(SparseCholesky, ReadsOnlyTheLowerTriangle) {
  const Eigen::SparseMatrix<double> A = randomSpd(120, 2, 2);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(120);
  SparseCholesky full, lower;
  full.factorize(A);
  lower.factorize(lowerOf(A));
  Eigen::VectorXd x1, x2;
  full.solve(b, x1);
  lower.solve(b, x2);
  EXPECT_LT((x1 - x2).norm() / x1.norm(), 1e-13);
  EXPECT_LT((Eigen::MatrixXd(A) * x2 - b).norm() / b.norm(), 1e-10);
}

TEST(SparseCholesky, ManyRightHandSidesEqualColumnByColumn) {
  const Eigen::SparseMatrix<double> A = lowerOf(randomSpd(250, 3, 3));
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(250, 37);
  SparseCholesky chol;
  chol.factorize(A);
  const Eigen::MatrixXd X = chol.solve(B);
  ASSERT_EQ(X.rows(), 250);
  ASSERT_EQ(X.cols(), 37);
  for (int j = 0; j < B.cols(); ++j) {
    Eigen::VectorXd x;
    chol.solve(B.col(j), x);
    EXPECT_LT((X.col(j) - x).norm(), 1e-12 * x.norm()) << "column " << j;
  }
  // A strided right-hand side (a block of a wider matrix) gives the same answer.
  Eigen::MatrixXd wide = Eigen::MatrixXd::Zero(260, 40);
  wide.block(5, 1, 250, 37) = B;
  const Eigen::MatrixXd Xs = chol.solve(wide.block(5, 1, 250, 37));
  EXPECT_LT((Xs - X).norm(), 1e-12 * X.norm());
}

TEST(SparseCholesky, ReusesTheSymbolicAnalysisForNewValues) {
  Eigen::SparseMatrix<double> A = lowerOf(randomSpd(200, 3, 4));
  SparseCholesky chol;
  chol.analyze(A);
  chol.factorize(A);
  EXPECT_EQ(chol.analyzeCount(), 1);
  // Same pattern, new values: numeric only, and the new solution is right.
  for (int k = 0; k < A.nonZeros(); ++k) A.valuePtr()[k] *= 1.5;
  for (int j = 0; j < A.cols(); ++j) A.coeffRef(j, j) += 2.0;  // existing entries only
  chol.factorize(A);
  EXPECT_EQ(chol.analyzeCount(), 1);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(200);
  Eigen::VectorXd x;
  chol.solve(b, x);
  const Eigen::MatrixXd Ad = Eigen::MatrixXd(A).selfadjointView<Eigen::Lower>();
  EXPECT_LT((Ad * x - b).norm() / b.norm(), 1e-10);
}

TEST(SparseCholesky, PatternChangeReanalyzesOrThrows) {
  const Eigen::SparseMatrix<double> A = lowerOf(randomSpd(150, 2, 5));
  const Eigen::SparseMatrix<double> B = lowerOf(randomSpd(150, 4, 6));
  ASSERT_NE(A.nonZeros(), B.nonZeros());
  SparseCholesky chol;
  chol.factorize(A);
  chol.factorize(B);
  EXPECT_EQ(chol.analyzeCount(), 2);
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(150);
  Eigen::VectorXd x;
  chol.solve(b, x);
  const Eigen::MatrixXd Bd = Eigen::MatrixXd(B).selfadjointView<Eigen::Lower>();
  EXPECT_LT((Bd * x - b).norm() / b.norm(), 1e-10);

  SparseCholeskyOptions strict;
  strict.reanalyze_on_pattern_change = false;
  SparseCholesky chol2(strict);
  chol2.factorize(A);
  try {
    chol2.factorize(B);
    FAIL() << "expected a pattern error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    EXPECT_NE(std::string(e.what()).find("pattern"), std::string::npos) << e.what();
  }
}

TEST(SparseCholesky, NotPositiveDefiniteNamesTheColumn) {
  // SPD except column 37, which is decoupled and has a negative diagonal.
  Eigen::SparseMatrix<double> A = randomSpd(120, 2, 7);
  for (int k = 0; k < A.outerSize(); ++k) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, k); it; ++it) {
      if (it.row() == 37 || it.col() == 37) it.valueRef() = (it.row() == it.col()) ? -1.0 : 0.0;
    }
  }
  SparseCholesky chol;
  try {
    chol.factorize(A);
    FAIL() << "expected kNumerical";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNumerical);
    const std::string msg = e.what();
    EXPECT_NE(msg.find("not positive definite"), std::string::npos) << msg;
    EXPECT_NE(msg.find("column 37 of the input"), std::string::npos) << msg;
  }
  EXPECT_FALSE(chol.ok());
  EXPECT_FALSE(chol.tryFactorize(A));
  EXPECT_FALSE(chol.failureMessage().empty());
  EXPECT_THROW((void)chol.solve(Eigen::MatrixXd::Ones(120, 1)), Error);
  // The same object recovers with a positive definite matrix of the same pattern.
  for (int k = 0; k < A.outerSize(); ++k) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, k); it; ++it) {
      if (it.row() == 37 && it.col() == 37) it.valueRef() = 3.0;
    }
  }
  EXPECT_TRUE(chol.tryFactorize(A));
  EXPECT_EQ(chol.analyzeCount(), 1);
  const Eigen::MatrixXd X = chol.solve(Eigen::MatrixXd::Ones(120, 1));
  EXPECT_LT((Eigen::MatrixXd(A) * X - Eigen::MatrixXd::Ones(120, 1)).norm(), 1e-9);
}

TEST(SparseCholesky, RejectsBadShapes) {
  SparseCholesky chol;
  Eigen::SparseMatrix<double> R(3, 4);
  EXPECT_THROW(chol.analyze(R), Error);
  EXPECT_THROW((void)chol.solve(Eigen::MatrixXd::Ones(3, 1)), Error);  // nothing factorized
  chol.factorize(lowerOf(randomSpd(10, 1, 8)));
  EXPECT_THROW((void)chol.solve(Eigen::MatrixXd::Ones(9, 1)), Error);
}
