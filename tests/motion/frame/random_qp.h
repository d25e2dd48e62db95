#pragma once
/// Seeded random QPs for the dense QP solver's tests and benchmark (tests/ fixture).
#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "core/types.h"
#include "motion/frame/dense_qp.h"

namespace skinbot::motion {

/// Random SPD n x n matrix Q diag(ev) Q^T: Q a random orthogonal matrix, eigenvalues spaced
/// logarithmically from 1 to cond (the condition number).
inline MatX randomSpd(int n, double cond, std::mt19937& rng) {
  std::normal_distribution<double> N(0, 1);
  MatX M(n, n);
  for (int i = 0; i < n * n; ++i) M.data()[i] = N(rng);
  Eigen::HouseholderQR<MatX> qr(M);
  const MatX Q = qr.householderQ();
  VecX ev(n);
  for (int i = 0; i < n; ++i) ev(i) = std::pow(cond, n > 1 ? double(i) / (n - 1) : 0.0);
  return Q * ev.asDiagonal() * Q.transpose();
}

/// rows x cols matrix of standard normal entries.
inline MatX randomMatrix(int rows, int cols, std::mt19937& rng) {
  std::normal_distribution<double> N(0, 1);
  MatX M(rows, cols);
  for (int i = 0; i < rows * cols; ++i) M.data()[i] = N(rng);
  return M;
}

/// A random feasible QP built around a known feasible point x_f: b_eq = A_eq x_f, and
/// b_in = A_in x_f - slack with a third of the slacks zero. g has standard normal entries times
/// g_scale: the default 10 pulls the unconstrained minimum far from x_f, so that many
/// inequalities (often most of n) are active at the solution; 1 leaves fewer active.
inline DenseQp randomFeasibleQp(int n, int m_eq, int m_in, std::mt19937& rng, double g_scale = 10) {
  std::uniform_real_distribution<double> U(0, 1);
  DenseQp qp;
  qp.H = randomSpd(n, std::pow(10.0, 1 + 3 * U(rng)), rng);
  qp.g = g_scale * randomMatrix(n, 1, rng);
  const VecX x_f = randomMatrix(n, 1, rng);
  qp.A_eq = randomMatrix(m_eq, n, rng);
  qp.b_eq = qp.A_eq * x_f;
  qp.A_in = randomMatrix(m_in, n, rng);
  qp.b_in = qp.A_in * x_f;
  for (int i = 0; i < m_in; ++i)
    if (U(rng) > 1.0 / 3) qp.b_in(i) -= U(rng);
  return qp;
}

/// A random feasible QP whose feasible point x_f lies `offset` (standard deviation per entry)
/// from the unconstrained minimum x_u = -H^-1 g: b_eq = A_eq x_f, b_in = A_in x_f - U(0, 1).
/// Rows with a^T (x_f - x_u) > slack are violated at x_u, so a small offset leaves few active
/// inequalities at the solution (about 10 of 200 for n = 100 and offset 0.05).
inline DenseQp randomQpNearOptimum(int n, int m_eq, int m_in, double offset, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(0, 1);
  DenseQp qp;
  qp.H = randomSpd(n, std::pow(10.0, 1 + 3 * U(rng)), rng);
  qp.g = randomMatrix(n, 1, rng);
  const VecX x_f = -qp.H.llt().solve(qp.g) + offset * randomMatrix(n, 1, rng);
  qp.A_eq = randomMatrix(m_eq, n, rng);
  qp.b_eq = qp.A_eq * x_f;
  qp.A_in = randomMatrix(m_in, n, rng);
  qp.b_in = qp.A_in * x_f;
  for (int i = 0; i < m_in; ++i) qp.b_in(i) -= U(rng);
  return qp;
}

}  // namespace skinbot::motion
