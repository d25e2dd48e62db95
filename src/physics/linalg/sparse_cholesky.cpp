#include "physics/linalg/sparse_cholesky.h"

#include <cholmod.h>

#include <chrono>
#include <cstring>
#include <vector>

#include "core/error.h"
#include "core/log.h"

namespace skinbot::physics::linalg {
namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

const char* statusName(int status) {
  switch (status) {
    case CHOLMOD_OK:
      return "CHOLMOD_OK";
    case CHOLMOD_NOT_INSTALLED:
      return "CHOLMOD_NOT_INSTALLED";
    case CHOLMOD_OUT_OF_MEMORY:
      return "CHOLMOD_OUT_OF_MEMORY";
    case CHOLMOD_TOO_LARGE:
      return "CHOLMOD_TOO_LARGE";
    case CHOLMOD_INVALID:
      return "CHOLMOD_INVALID";
    case CHOLMOD_GPU_PROBLEM:
      return "CHOLMOD_GPU_PROBLEM";
    case CHOLMOD_NOT_POSDEF:
      return "CHOLMOD_NOT_POSDEF";
    case CHOLMOD_DSMALL:
      return "CHOLMOD_DSMALL";
    default:
      return "unknown CHOLMOD status";
  }
}

/// A non-owning CHOLMOD view of a compressed Eigen matrix, lower triangle (stype = -1).
cholmod_sparse sparseView(const Eigen::SparseMatrix<double>& A) {
  cholmod_sparse s;
  std::memset(&s, 0, sizeof(s));
  s.nrow = static_cast<size_t>(A.rows());
  s.ncol = static_cast<size_t>(A.cols());
  s.nzmax = static_cast<size_t>(A.nonZeros());
  s.p = const_cast<int*>(A.outerIndexPtr());
  s.i = const_cast<int*>(A.innerIndexPtr());
  s.nz = nullptr;
  s.x = const_cast<double*>(A.valuePtr());
  s.z = nullptr;
  s.stype = -1;  // use the lower triangle, ignore entries above the diagonal
  s.itype = CHOLMOD_INT;
  s.xtype = CHOLMOD_REAL;
  s.dtype = CHOLMOD_DOUBLE;
  s.sorted = 1;  // Eigen keeps inner indices sorted within each column
  s.packed = 1;
  return s;
}

}  // namespace

struct SparseCholesky::Impl {
  SparseCholeskyOptions options;
  cholmod_common common;
  cholmod_factor* L = nullptr;
  cholmod_dense* X = nullptr;  // solve2 workspaces, reused across calls
  cholmod_dense* Y = nullptr;
  cholmod_dense* E = nullptr;
  int n = 0;
  std::vector<int> outer;  // analyzed pattern
  std::vector<int> inner;
  bool factor_ok = false;
  int analyze_count = 0;
  double analyze_s = 0.0, factorize_s = 0.0, solve_s = 0.0;
  double flops = 0.0;
  std::string failure;
  Eigen::SparseMatrix<double> compressed;  // scratch for uncompressed inputs
  Eigen::MatrixXd contiguous;              // scratch for strided right-hand sides

  void solveRaw(const double* B, Eigen::Index k, double* out);
  void checkSolvable(Eigen::Index rows) const;

  explicit Impl(const SparseCholeskyOptions& o) : options(o) {
    cholmod_start(&common);
    common.print = 0;  // errors are reported through skinbot::Error instead of stdout
    common.supernodal = o.force_simplicial   ? CHOLMOD_SIMPLICIAL
                        : o.force_supernodal ? CHOLMOD_SUPERNODAL
                                             : CHOLMOD_AUTO;
    // A simplicial factor stays LL^T (not CHOLMOD's default LDL^T), like the supernodal one.
    if (o.force_simplicial) common.final_ll = 1;
  }
  ~Impl() {
    freeFactor();
    cholmod_finish(&common);
  }
  void freeFactor() {
    if (L) cholmod_free_factor(&L, &common);
    if (X) cholmod_free_dense(&X, &common);
    if (Y) cholmod_free_dense(&Y, &common);
    if (E) cholmod_free_dense(&E, &common);
    L = nullptr;
    X = Y = E = nullptr;
    factor_ok = false;
  }

  const Eigen::SparseMatrix<double>& compressedInput(const Eigen::SparseMatrix<double>& A) {
    if (A.isCompressed()) return A;
    compressed = A;
    compressed.makeCompressed();
    return compressed;
  }

  bool samePattern(const Eigen::SparseMatrix<double>& A) const {
    if (A.rows() != n || A.cols() != n) return false;
    if (static_cast<size_t>(A.nonZeros()) != inner.size()) return false;
    if (std::memcmp(A.outerIndexPtr(), outer.data(), sizeof(int) * (n + 1)) != 0) return false;
    return std::memcmp(A.innerIndexPtr(), inner.data(), sizeof(int) * inner.size()) == 0;
  }
};

SparseCholesky::SparseCholesky(const SparseCholeskyOptions& options)
    : impl_(std::make_unique<Impl>(options)) {}
SparseCholesky::~SparseCholesky() = default;
SparseCholesky::SparseCholesky(SparseCholesky&&) noexcept = default;
SparseCholesky& SparseCholesky::operator=(SparseCholesky&&) noexcept = default;

void SparseCholesky::analyze(const Eigen::SparseMatrix<double>& A_in) {
  Impl& m = *impl_;
  if (A_in.rows() != A_in.cols() || A_in.rows() == 0) {
    throwBadInput("SparseCholesky::analyze: matrix must be square and non-empty, got " +
                  std::to_string(A_in.rows()) + " by " + std::to_string(A_in.cols()));
  }
  const auto t0 = std::chrono::steady_clock::now();
  const Eigen::SparseMatrix<double>& A = m.compressedInput(A_in);
  m.freeFactor();
  m.n = static_cast<int>(A.rows());
  m.outer.assign(A.outerIndexPtr(), A.outerIndexPtr() + m.n + 1);
  m.inner.assign(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros());
  cholmod_sparse s = sparseView(A);
  m.L = cholmod_analyze(&s, &m.common);
  if (!m.L || m.common.status < 0) {
    const int status = m.common.status;
    m.freeFactor();
    m.n = 0;
    m.outer.clear();
    m.inner.clear();
    throwNumerical(std::string("SparseCholesky::analyze: CHOLMOD symbolic analysis of a ") +
                   std::to_string(A.rows()) + " by " + std::to_string(A.rows()) +
                   " matrix failed (" + statusName(status) + ")");
  }
  m.flops = m.common.fl;
  ++m.analyze_count;
  m.analyze_s = secondsSince(t0);
}

bool SparseCholesky::tryFactorize(const Eigen::SparseMatrix<double>& A_in) {
  Impl& m = *impl_;
  const Eigen::SparseMatrix<double>& A = m.compressedInput(A_in);
  if (!m.L) {
    analyze(A);
  } else if (!m.samePattern(A)) {
    if (!m.options.reanalyze_on_pattern_change) {
      throwBadInput("SparseCholesky::factorize: sparsity pattern differs from the analyzed one (" +
                    std::to_string(A.rows()) + " by " + std::to_string(A.cols()) + ", " +
                    std::to_string(A.nonZeros()) + " stored entries, analyzed " +
                    std::to_string(m.n) + " by " + std::to_string(m.n) + ", " +
                    std::to_string(m.inner.size()) + "); call analyze() first");
    }
    log::info("SparseCholesky: sparsity pattern changed (" + std::to_string(m.inner.size()) +
              " -> " + std::to_string(A.nonZeros()) +
              " stored entries); re-running the symbolic analysis");
    analyze(A);
  }
  const auto t0 = std::chrono::steady_clock::now();
  m.factor_ok = false;
  m.failure.clear();
  cholmod_sparse s = sparseView(A);
  const int r = cholmod_factorize(&s, m.L, &m.common);
  m.factorize_s = secondsSince(t0);
  if (m.common.status == CHOLMOD_NOT_POSDEF) {
    const size_t minor = m.L->minor;
    const int* perm = static_cast<const int*>(m.L->Perm);
    const long long original =
        (perm && minor < static_cast<size_t>(m.n)) ? perm[minor] : static_cast<long long>(minor);
    m.failure = "SparseCholesky::factorize: the " + std::to_string(m.n) + " by " +
                std::to_string(m.n) +
                " matrix is not positive definite (CHOLMOD_NOT_POSDEF): pivot " +
                std::to_string(minor) + " of the permuted matrix failed, which is column " +
                std::to_string(original) + " of the input";
    return false;
  }
  if (!r || m.common.status < 0) {
    throwNumerical(std::string("SparseCholesky::factorize: CHOLMOD numeric factorization of a ") +
                   std::to_string(m.n) + " by " + std::to_string(m.n) + " matrix failed (" +
                   statusName(m.common.status) + ")");
  }
  if (m.common.status != CHOLMOD_OK) {
    log::warn(std::string("SparseCholesky::factorize: CHOLMOD warning ") +
              statusName(m.common.status) + " (the factor may be inaccurate)");
  }
  m.factor_ok = true;
  return true;
}

void SparseCholesky::factorize(const Eigen::SparseMatrix<double>& A) {
  if (!tryFactorize(A)) throw Error(ErrorKind::kNumerical, impl_->failure);
}

void SparseCholesky::Impl::solveRaw(const double* B, Eigen::Index k, double* out) {
  const auto t0 = std::chrono::steady_clock::now();
  cholmod_dense b;
  std::memset(&b, 0, sizeof(b));
  b.nrow = static_cast<size_t>(n);
  b.ncol = static_cast<size_t>(k);
  b.d = static_cast<size_t>(n);
  b.nzmax = b.d * b.ncol;
  b.x = const_cast<double*>(B);  // CHOLMOD only reads B
  b.z = nullptr;
  b.xtype = CHOLMOD_REAL;
  b.dtype = CHOLMOD_DOUBLE;
  const int r = cholmod_solve2(CHOLMOD_A, L, &b, nullptr, &X, nullptr, &Y, &E, &common);
  if (!r || !X || common.status < 0) {
    throwNumerical(std::string("SparseCholesky::solve: CHOLMOD solve of a ") + std::to_string(n) +
                   " by " + std::to_string(n) + " system with " + std::to_string(k) +
                   " right-hand sides failed (" + statusName(common.status) + ")");
  }
  const double* x = static_cast<const double*>(X->x);
  const size_t d = X->d;
  for (Eigen::Index j = 0; j < k; ++j) {
    std::memcpy(out + static_cast<size_t>(n) * static_cast<size_t>(j),
                x + d * static_cast<size_t>(j), sizeof(double) * static_cast<size_t>(n));
  }
  solve_s = secondsSince(t0);
}

void SparseCholesky::Impl::checkSolvable(Eigen::Index rows) const {
  if (!factor_ok) throwInternal("SparseCholesky::solve: no successful factorization to solve with");
  if (rows != n) {
    throwBadInput("SparseCholesky::solve: right-hand side has " + std::to_string(rows) +
                  " rows, the factor is " + std::to_string(n) + " by " + std::to_string(n));
  }
}

void SparseCholesky::solve(const Eigen::Ref<const Eigen::MatrixXd>& B, Eigen::MatrixXd& X) {
  Impl& m = *impl_;
  m.checkSolvable(B.rows());
  const Eigen::Index k = B.cols();
  if (X.rows() != m.n || X.cols() != k) X.resize(m.n, k);
  if (k == 0) return;
  if (B.outerStride() == m.n) {
    m.solveRaw(B.data(), k, X.data());
  } else {
    m.contiguous = B;
    m.solveRaw(m.contiguous.data(), k, X.data());
  }
}

Eigen::MatrixXd SparseCholesky::solve(const Eigen::Ref<const Eigen::MatrixXd>& B) {
  Eigen::MatrixXd X;
  solve(B, X);
  return X;
}

void SparseCholesky::solve(const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::VectorXd& x) {
  Impl& m = *impl_;
  m.checkSolvable(b.size());
  if (x.size() != m.n) x.resize(m.n);
  m.solveRaw(b.data(), 1, x.data());
}

bool SparseCholesky::analyzed() const { return impl_->L != nullptr; }
bool SparseCholesky::ok() const { return impl_->factor_ok; }
int SparseCholesky::rows() const { return impl_->n; }
long long SparseCholesky::analyzedNonZeros() const {
  return static_cast<long long>(impl_->inner.size());
}
double SparseCholesky::factorNonZeros() const {
  if (!impl_->L || !impl_->factor_ok) return 0.0;
  return impl_->L->is_super ? static_cast<double>(impl_->L->xsize) : impl_->common.lnz;
}
double SparseCholesky::factorizationFlops() const { return impl_->flops; }
bool SparseCholesky::isSupernodal() const { return impl_->L && impl_->L->is_super; }
std::string SparseCholesky::orderingName() const {
  if (!impl_->L) return "none";
  switch (impl_->L->ordering) {
    case CHOLMOD_NATURAL:
      return "natural";
    case CHOLMOD_GIVEN:
      return "given";
    case CHOLMOD_AMD:
      return "AMD";
    case CHOLMOD_METIS:
      return "METIS";
    case CHOLMOD_NESDIS:
      return "NESDIS";
    case CHOLMOD_COLAMD:
      return "COLAMD";
    case CHOLMOD_POSTORDERED:
      return "postordered";
    default:
      return "unknown";
  }
}
int SparseCholesky::analyzeCount() const { return impl_->analyze_count; }
double SparseCholesky::analyzeTimeSeconds() const { return impl_->analyze_s; }
double SparseCholesky::factorizationTimeSeconds() const { return impl_->factorize_s; }
double SparseCholesky::solveTimeSeconds() const { return impl_->solve_s; }
const std::string& SparseCholesky::failureMessage() const { return impl_->failure; }

}  // namespace skinbot::physics::linalg
