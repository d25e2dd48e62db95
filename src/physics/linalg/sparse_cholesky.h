#pragma once
/// SparseCholesky: the one adapter around SuiteSparse CHOLMOD (supernodal LL^T). cholmod.h is
/// included only in sparse_cholesky.cpp; callers see Eigen types.
///
/// Typical use, with a sparsity pattern that stays fixed across many factorizations:
///   SparseCholesky chol;
///   chol.analyze(A);             // symbolic: fill-reducing ordering (CHOLMOD picks AMD or
///                                // METIS), supernodal structure; done once per pattern
///   chol.factorize(A);           // numeric only; same pattern as analyze()
///   MatX X = chol.solve(B);      // many right-hand sides in one call (B is n by k)
///
/// Only the lower triangle of A is read (entries with row >= column); the upper triangle may be
/// present (it is ignored) or absent. Indices are 32-bit (CHOLMOD's int interface, matching
/// Eigen::SparseMatrix<double>'s default StorageIndex).
///
/// Speed: CHOLMOD's supernodal kernels call the system BLAS. On Debian 12 install
/// libopenblas0-pthread (otherwise the reference BLAS is several times slower) and set
/// OPENBLAS_NUM_THREADS to the number of cores the process may use; idle OpenBLAS threads spin.
///
/// Not thread-safe: one object must not be used from two threads at once (CHOLMOD keeps
/// workspace in its cholmod_common).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <string>

namespace skinbot::physics::linalg {

/// Options for SparseCholesky. Defaults suit FEM stiffness matrices.
struct SparseCholeskyOptions {
  /// When factorize() sees a sparsity pattern different from the analyzed one: true re-runs
  /// analyze() automatically and logs one info line; false throws Error(kBadInput).
  bool reanalyze_on_pattern_change = true;
  /// Force a supernodal factorization (true, default: fastest for 3D meshes) or let CHOLMOD
  /// choose between simplicial and supernodal from the flop count (false).
  bool force_supernodal = true;
  /// Force a simplicial (column-by-column, no BLAS) LL^T instead; overrides force_supernodal.
  /// On the walking beetle's skin (tests/bench/bench_walk.cpp) it factorizes 17% faster at
  /// 1,500 vertices and 29% slower at 3,000, and solves many right-hand sides more slowly.
  bool force_simplicial = false;
};

/// Sparse symmetric positive definite factorization A = L L^T (with a fill-reducing permutation).
class SparseCholesky {
 public:
  explicit SparseCholesky(const SparseCholeskyOptions& options = {});
  ~SparseCholesky();
  SparseCholesky(SparseCholesky&&) noexcept;
  SparseCholesky& operator=(SparseCholesky&&) noexcept;
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  /// Symbolic analysis of A's lower-triangle pattern (values are not read). Replaces any previous
  /// analysis and factorization.
  ///   A  n by n, square, n >= 1; compressed or not (an uncompressed A is copied once).
  /// Throws Error(kBadInput) if A is not square or empty, Error(kNumerical) if CHOLMOD fails.
  void analyze(const Eigen::SparseMatrix<double>& A);

  /// Numeric factorization of A with the analyzed pattern (analyze() is called first if there is
  /// no analysis yet). The pattern (outer and inner index arrays) is compared with the analyzed
  /// one in O(nnz); if it differs, see SparseCholeskyOptions::reanalyze_on_pattern_change.
  ///   A  n by n, same pattern as given to analyze()
  /// Throws Error(kNumerical) if A is not positive definite, naming the failing pivot column
  /// (in the original numbering) and CHOLMOD's status.
  void factorize(const Eigen::SparseMatrix<double>& A);

  /// Like factorize() but returns false instead of throwing when A is not positive definite
  /// (failureMessage() then says why); other failures still throw.
  [[nodiscard]] bool tryFactorize(const Eigen::SparseMatrix<double>& A);

  /// Solves A X = B for all columns of B in one CHOLMOD call.
  ///   B  n by k (k >= 1), any outer stride
  ///   returns X  n by k
  /// Precondition: a successful factorize(). Throws Error(kInternal) otherwise.
  [[nodiscard]] Eigen::MatrixXd solve(const Eigen::Ref<const Eigen::MatrixXd>& B);
  /// Same, writing into X (resized to n by k only if its size differs; no allocation otherwise
  /// beyond CHOLMOD's reused workspace).
  void solve(const Eigen::Ref<const Eigen::MatrixXd>& B, Eigen::MatrixXd& X);
  /// Same for one right-hand side: b and x have n entries (x resized if needed).
  void solve(const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::VectorXd& x);

  /// True after analyze() (and until a failed analysis).
  [[nodiscard]] bool analyzed() const;
  /// True after a successful factorize()/tryFactorize() and until the next attempt fails.
  [[nodiscard]] bool ok() const;
  /// Matrix size n (0 before analyze()).
  [[nodiscard]] int rows() const;
  /// Number of stored entries of the analyzed input (its outer/inner arrays), for pattern checks.
  [[nodiscard]] long long analyzedNonZeros() const;
  /// Stored entries of the factor L after a successful factorize() (supernodal: including the
  /// explicit zeros of supernode amalgamation); 0 before.
  [[nodiscard]] double factorNonZeros() const;
  /// Floating-point operations of one numeric factorization, as estimated by the analysis.
  [[nodiscard]] double factorizationFlops() const;
  /// True if the current factor is supernodal.
  [[nodiscard]] bool isSupernodal() const;
  /// Name of the ordering CHOLMOD selected ("AMD", "METIS", "NESDIS", "natural", ...).
  [[nodiscard]] std::string orderingName() const;
  /// How many times analyze() ran (explicitly or from a pattern change), for tests and logs.
  [[nodiscard]] int analyzeCount() const;
  /// Wall-clock seconds of the most recent analyze(), factorize() and solve() calls.
  [[nodiscard]] double analyzeTimeSeconds() const;
  [[nodiscard]] double factorizationTimeSeconds() const;
  [[nodiscard]] double solveTimeSeconds() const;
  /// Why the last tryFactorize() returned false (empty after a success).
  [[nodiscard]] const std::string& failureMessage() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace skinbot::physics::linalg
