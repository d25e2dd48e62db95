#include "motion/frame/dense_qp.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.h"

namespace skinbot::motion {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = std::numeric_limits<double>::epsilon();
/// A new normal whose component outside the span of the active normals is below this fraction
/// of its length is taken as linearly dependent on them (z = 0).
constexpr double kDependentFraction = 1e-10;
/// Entries of the dual direction r below this fraction of max |r| are roundoff, not blockers.
constexpr double kBlockingFraction = 1e-12;

// ---- input checks ----

void checkFinite(const Eigen::Ref<const MatX>& m, const char* name) {
  if (m.allFinite()) return;
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      if (!std::isfinite(m(i, j))) {
        std::ostringstream s;
        s << "dense QP: " << name << "(" << i << ", " << j << ") = " << m(i, j)
          << " is not finite; expected finite data";
        throwBadInput(s.str());
      }
}

void checkConstraintSizes(const MatX& A, const VecX& b, Eigen::Index n, const char* a_name,
                          const char* b_name) {
  std::ostringstream s;
  if (A.rows() > 0 && A.cols() != n) {
    s << "dense QP: " << a_name << " is " << A.rows() << " x " << A.cols() << ", expected " << n
      << " columns (the size of H)";
    throwBadInput(s.str());
  }
  if (A.rows() == 0 && A.cols() != 0 && A.cols() != n) {
    s << "dense QP: " << a_name << " has zero rows and " << A.cols() << " columns, expected 0 or "
      << n << " columns";
    throwBadInput(s.str());
  }
  if (b.size() != A.rows()) {
    s << "dense QP: " << b_name << " has " << b.size() << " entries, expected " << A.rows()
      << " (the rows of " << a_name << ")";
    throwBadInput(s.str());
  }
}

void validate(const DenseQp& qp, const QpOptions& o) {
  const Eigen::Index n = qp.H.rows();
  std::ostringstream s;
  if (n == 0 || qp.H.cols() != n) {
    s << "dense QP: H is " << qp.H.rows() << " x " << qp.H.cols()
      << ", expected a square n x n matrix with n >= 1";
    throwBadInput(s.str());
  }
  if (qp.g.size() != n) {
    s << "dense QP: g has " << qp.g.size() << " entries, expected " << n << " (the size of H)";
    throwBadInput(s.str());
  }
  checkConstraintSizes(qp.A_eq, qp.b_eq, n, "A_eq", "b_eq");
  checkConstraintSizes(qp.A_in, qp.b_in, n, "A_in", "b_in");
  checkFinite(qp.H, "H");
  checkFinite(qp.g, "g");
  checkFinite(qp.A_eq, "A_eq");
  checkFinite(qp.b_eq, "b_eq");
  checkFinite(qp.A_in, "A_in");
  checkFinite(qp.b_in, "b_in");
  if (!(o.tolerance > 0) || !std::isfinite(o.tolerance)) {
    s << "dense QP: options.tolerance = " << o.tolerance << ", expected a finite value > 0";
    throwBadInput(s.str());
  }
  if (o.max_iterations < 0) {
    s << "dense QP: options.max_iterations = " << o.max_iterations
      << ", expected >= 0 (0 = 10 (n + m_in) + 100)";
    throwBadInput(s.str());
  }
}

// ---- the factorization J = L^-T Q, R and its updates ----

/// Everything the iteration changes, sized once before the loop.
struct Workspace {
  int n = 0;
  int q = 0;                ///< active constraints
  MatX J;                   ///< n x n: L^-T Q; columns 0..q-1 are J1, the rest J2
  MatX R;                   ///< n x n: upper triangle of its top-left q x q block is R
  VecX d;                   ///< n: J^T a for the candidate normal a
  VecX z;                   ///< n: primal step direction J2 J2^T a
  VecX r;                   ///< n: dual step direction R^-1 J1^T a (first q entries)
  VecX u;                   ///< n: multipliers of the active constraints
  std::vector<int> active;  ///< n: constraint ids (equality i -> i, inequality j -> m_eq + j)
};

/// A Givens rotation [c s; -s c] taking (a, b) to (h, 0).
struct Givens {
  double c = 1, s = 0, h = 0;
  Givens(double a, double b) : h(std::hypot(a, b)) {
    if (h > 0) c = a / h, s = b / h;
  }
  void apply(double& a, double& b) const {
    const double t = c * a + s * b;
    b = -s * a + c * b;
    a = t;
  }
  /// The same rotation on columns i and k of M (n rows, contiguous columns).
  void applyToColumns(MatX& M, int i, int k) const {
    double* mi = M.col(i).data();
    double* mk = M.col(k).data();
    for (Eigen::Index row = 0; row < M.rows(); ++row) {
      const double a = mi[row], b = mk[row];
      mi[row] = c * a + s * b;
      mk[row] = -s * a + c * b;
    }
  }
};

/// d = J^T a; z = J2 d2 and r = R^-1 d1 unless a lies in the span of the active normals
/// (returns false then: z is not computed and the step is dual only).
bool stepDirections(Workspace& w, const Eigen::Ref<const VecX>& a) {
  const int n = w.n, q = w.q;
  w.d.noalias() = w.J.transpose() * a;
  if (q > 0) {
    w.r.head(q) = w.d.head(q);
    w.R.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(w.r.head(q));
  }
  const double d_norm = w.d.norm();
  const double d2_norm = w.d.tail(n - q).norm();
  if (q == n || d2_norm <= kDependentFraction * d_norm) return false;
  w.z.noalias() = w.J.rightCols(n - q) * w.d.tail(n - q);
  return true;
}

/// Adds constraint `id` with multiplier `u_new`, using w.d = J^T a and w.z = J2 d2 from
/// stepDirections (J has not changed since; w.z is overwritten). One Householder reflection P = I -
/// beta v v^T with v = d2 + sigma |d2| e_1 maps d2 to -sigma |d2| e_1, R's new diagonal; J2 becomes
/// J2 P, and J2 v = z + sigma |d2| J(:, q) is known already, so the update is one rank-1 product.
void addConstraint(Workspace& w, int id, double u_new) {
  const int n = w.n, q = w.q, m = n - q;
  if (m > 1) {
    auto d2 = w.d.tail(m);
    const double alpha = d2.norm();
    const double sigma = d2(0) >= 0 ? 1.0 : -1.0;
    const double v0 = d2(0) + sigma * alpha;                        // v = (v0, d2(1..m-1))
    const double beta = 1.0 / (alpha * (alpha + std::abs(d2(0))));  // 2 / v^T v
    // w.z <- beta J2 v = beta (J2 d2 + sigma alpha J(:, q)); then J2 -= (beta J2 v) v^T.
    w.z.noalias() += (sigma * alpha) * w.J.col(q);
    w.z *= beta;
    w.J.col(q).noalias() -= v0 * w.z;
    w.J.rightCols(m - 1).noalias() -= w.z * d2.tail(m - 1).transpose();
    d2(0) = -sigma * alpha;
  }
  w.R.col(q).head(q + 1) = w.d.head(q + 1);
  w.u(q) = u_new;
  w.active[q] = id;
  w.q = q + 1;
}

/// Drops the active constraint at position k: shift R's columns, active ids and multipliers
/// left, then restore R's triangle with rotations on rows (j, j+1), applied to J's columns too.
void dropConstraint(Workspace& w, int k) {
  const int q = w.q;
  for (int j = k; j < q - 1; ++j) {
    w.R.col(j).head(j + 2) = w.R.col(j + 1).head(j + 2);
    w.active[j] = w.active[j + 1];
    w.u(j) = w.u(j + 1);
  }
  for (int j = k; j < q - 1; ++j) {
    const Givens g(w.R(j, j), w.R(j + 1, j));
    w.R(j, j) = g.h;
    w.R(j + 1, j) = 0;
    for (int l = j + 1; l < q - 1; ++l) g.apply(w.R(j, l), w.R(j + 1, l));
    g.applyToColumns(w.J, j, j + 1);
  }
  w.q = q - 1;
}

/// Feasibility test of one row: residual against tolerance * max(1, |b|, |a^T x|).
double rowScale(double b, double ax) { return std::max({1.0, std::abs(b), std::abs(ax)}); }

}  // namespace

const char* qpStatusName(QpStatus s) {
  switch (s) {
    case QpStatus::kOptimal:
      return "optimal";
    case QpStatus::kInfeasible:
      return "infeasible";
    case QpStatus::kIterationLimit:
      return "iteration limit";
    case QpStatus::kNumerical:
      return "numerical";
  }
  return "numerical";
}

QpResult solveDenseQp(const DenseQp& qp, const QpOptions& options) {
  validate(qp, options);
  const int n = static_cast<int>(qp.H.rows());
  const int m_eq = static_cast<int>(qp.A_eq.rows());
  const int m_in = static_cast<int>(qp.A_in.rows());
  const double tol = options.tolerance;
  const int max_iterations =
      options.max_iterations > 0 ? options.max_iterations : 10 * (n + m_in) + 100;

  QpResult res;
  res.x = VecX::Zero(n);
  res.y_eq = VecX::Zero(m_eq);
  res.y_in = VecX::Zero(m_in);

  // ---- factorize H = L L^T in R's storage (its lower triangle), J = L^-T, x = -H^-1 g ----
  // R is only read in the upper triangle of its first q columns, written as constraints are
  // added, so L may stay below it.
  Workspace w;
  w.n = n;
  w.R = qp.H;
  VecX& x = res.x;
  {
    const Eigen::LLT<Eigen::Ref<MatX>, Eigen::Lower> llt(w.R);
    if (llt.info() != Eigen::Success) {
      res.status = QpStatus::kNumerical;
      res.message =
          "H is not positive definite (its Cholesky factorization failed); the caller "
          "must regularise H";
      return res;
    }
    const double max_h = qp.H.diagonal().cwiseAbs().maxCoeff();
    for (int i = 0; i < n; ++i) {
      const double pivot = w.R(i, i) * w.R(i, i);
      if (!(pivot > n * kEps * max_h)) {
        std::ostringstream s;
        s << "H is numerically singular: Cholesky pivot " << i << " is " << pivot
          << " against a largest diagonal entry " << max_h << "; the caller must regularise H";
        res.status = QpStatus::kNumerical;
        res.message = s.str();
        return res;
      }
    }
    // J = L^-T is upper triangular: column j solves L^T(0..j, 0..j) y = e_j (a third of the
    // work of a triangular solve against the full identity).
    w.J.setZero(n, n);
    for (int j = 0; j < n; ++j) {
      w.J(j, j) = 1.0;
      w.R.topLeftCorner(j + 1, j + 1)
          .transpose()
          .triangularView<Eigen::Upper>()
          .solveInPlace(w.J.col(j).head(j + 1));
    }
    x = -llt.solve(qp.g);
  }
  w.d.resize(n);
  w.z.resize(n);
  w.r.resize(n);
  w.u.resize(n);
  w.active.assign(n, -1);
  // The candidate's normal, copied contiguous from its row; A_in x and the row norms.
  VecX a(n);
  const VecX row_norm_in = m_in > 0 ? VecX(qp.A_in.rowwise().norm()) : VecX();
  VecX ax_in(m_in);
  std::vector<char> is_active_in(m_in, 0);

  int iterations = 0;
  auto finish = [&](QpStatus status, std::string message) -> QpResult {
    res.status = status;
    res.message = std::move(message);
    res.iterations = iterations;
    res.active_in.reserve(w.q);
    for (int j = 0; j < w.q; ++j) {
      const int id = w.active[j];
      if (id < m_eq) {
        res.y_eq(id) = w.u(j);
      } else {
        res.y_in(id - m_eq) = std::max(w.u(j), 0.0);
        res.active_in.push_back(id - m_eq);
      }
    }
    std::sort(res.active_in.begin(), res.active_in.end());
    res.objective = 0.5 * x.dot(qp.H.selfadjointView<Eigen::Lower>() * x) + qp.g.dot(x);
    if (!x.allFinite() && res.status == QpStatus::kOptimal) {
      res.status = QpStatus::kNumerical;
      res.message = "the iterate became non-finite";
    }
    return res;
  };
  auto limitReached = [&]() {
    std::ostringstream s;
    s << "iteration limit " << max_iterations << " reached with " << w.q << " active constraints";
    return finish(QpStatus::kIterationLimit, s.str());
  };

  // ---- equalities first: full steps, no sign restriction on their multipliers ----
  for (int i = 0; i < m_eq; ++i) {
    if (iterations >= max_iterations) return limitReached();
    ++iterations;
    a = qp.A_eq.row(i).transpose();
    const bool independent = stepDirections(w, a);
    const double ax = a.dot(x);
    const double s = ax - qp.b_eq(i);
    if (!independent) {
      if (std::abs(s) <= tol * rowScale(qp.b_eq(i), ax)) continue;  // consistent, redundant
      std::ostringstream m;
      m << "equality row " << i << " of A_eq is a linear combination of earlier equality rows "
        << "but its right-hand side disagrees by " << s;
      return finish(QpStatus::kInfeasible, m.str());
    }
    const double t = -s / w.z.dot(a);
    if (!std::isfinite(t)) return finish(QpStatus::kNumerical, "non-finite step on A_eq row");
    x.noalias() += t * w.z;
    w.u.head(w.q).noalias() -= t * w.r.head(w.q);
    addConstraint(w, i, t);
  }

  // ---- inequalities: add the most violated one until none is ----
  for (;;) {
    ax_in.noalias() = qp.A_in * x;
    int p = -1;
    double worst = 0;
    for (int i = 0; i < m_in; ++i) {
      if (is_active_in[i]) continue;
      const double s = ax_in(i) - qp.b_in(i);
      if (s >= -tol * rowScale(qp.b_in(i), ax_in(i))) continue;
      const double score = row_norm_in(i) > 0 ? -s / row_norm_in(i) : kInf;
      if (p < 0 || score > worst) p = i, worst = score;
    }
    if (p < 0) break;

    a = qp.A_in.row(p).transpose();
    double u_plus = 0;  // multiplier of the candidate p
    for (;;) {
      if (iterations >= max_iterations) return limitReached();
      ++iterations;
      const bool independent = stepDirections(w, a);
      // Dual step length: the first active inequality multiplier to reach zero.
      double t1 = kInf;
      int k = -1;
      const double r_max = w.q > 0 ? w.r.head(w.q).cwiseAbs().maxCoeff() : 0.0;
      for (int j = 0; j < w.q; ++j) {
        if (w.active[j] < m_eq || !(w.r(j) > kBlockingFraction * r_max)) continue;
        const double tj = w.u(j) / w.r(j);
        if (tj < t1) t1 = tj, k = j;
      }
      if (!independent) {
        if (k < 0) {
          std::ostringstream m;
          m << "inequality row " << p << " of A_in is violated by " << qp.b_in(p) - a.dot(x)
            << " and cannot be satisfied together with the active constraints (its normal is "
               "a non-negative combination of theirs: the dual is unbounded)";
          return finish(QpStatus::kInfeasible, m.str());
        }
        // Dual-only step, then drop the blocking constraint.
        w.u.head(w.q).noalias() -= t1 * w.r.head(w.q);
        u_plus += t1;
        w.u(k) = 0;
        is_active_in[w.active[k] - m_eq] = 0;
        dropConstraint(w, k);
        continue;
      }
      // Primal step length: the full step that makes row p active.
      const double s_p = a.dot(x) - qp.b_in(p);
      const double t2 = std::max(-s_p / w.z.dot(a), 0.0);
      const double t = std::min(t1, t2);
      if (!std::isfinite(t)) return finish(QpStatus::kNumerical, "non-finite step on A_in row");
      x.noalias() += t * w.z;
      w.u.head(w.q).noalias() -= t * w.r.head(w.q);
      u_plus += t;
      if (t2 <= t1) {  // full step: p becomes active
        addConstraint(w, m_eq + p, u_plus);
        is_active_in[p] = 1;
        break;
      }
      // Partial step: drop the blocking constraint and try p again.
      w.u(k) = 0;
      is_active_in[w.active[k] - m_eq] = 0;
      dropConstraint(w, k);
    }
  }

  // Equalities stay satisfied up to roundoff; a drift beyond the tolerance is numerical trouble.
  for (int i = 0; i < m_eq; ++i) {
    const double ax = qp.A_eq.row(i).dot(x);
    if (std::abs(ax - qp.b_eq(i)) > tol * rowScale(qp.b_eq(i), ax)) {
      std::ostringstream m;
      m << "equality row " << i << " of A_eq drifted to a residual " << ax - qp.b_eq(i)
        << " (tolerance " << tol << " relative); H or the constraints are ill-conditioned";
      return finish(QpStatus::kNumerical, m.str());
    }
  }
  return finish(QpStatus::kOptimal, "");
}

}  // namespace skinbot::motion
