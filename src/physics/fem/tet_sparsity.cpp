#include "physics/fem/tet_sparsity.h"

#include <algorithm>
#include <string>

#include "core/error.h"

namespace skinbot::physics::fem {

TetHessianPattern::TetHessianPattern(const MatX4i& T, int num_vertices) : T_(T) {
  const int n = num_vertices;
  // Neighbours with a larger or equal index, per vertex (the lower triangle of the vertex graph).
  std::vector<std::vector<int>> upper(n);
  for (int v = 0; v < n; ++v) upper[v].push_back(v);
  for (int t = 0; t < T.rows(); ++t) {
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b < 4; ++b) {
        if (T(t, a) < T(t, b)) upper[T(t, a)].push_back(T(t, b));
      }
    }
  }
  long long nnz = 0;
  for (auto& list : upper) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    // 3 columns: the diagonal block contributes 3 + 2 + 1 rows, each other neighbour 3 rows each.
    nnz += 6 + 9 * static_cast<long long>(list.size() - 1);
  }
  if (nnz > 2147483647LL) {
    throwBadInput("TetHessianPattern: " + std::to_string(nnz) +
                  " stored entries exceed the 32-bit index range");
  }
  const int N = 3 * n;
  std::vector<int> outer(N + 1), inner(static_cast<size_t>(nnz));
  std::vector<double> zeros(static_cast<size_t>(nnz), 0.0);
  diagonal_slot_.resize(N);
  int pos = 0;
  for (int v = 0; v < n; ++v) {
    for (int c = 0; c < 3; ++c) {
      const int col = 3 * v + c;
      outer[col] = pos;
      diagonal_slot_[col] = pos;
      for (int r = col; r < 3 * v + 3; ++r) inner[pos++] = r;
      for (size_t k = 1; k < upper[v].size(); ++k) {
        for (int r = 0; r < 3; ++r) inner[pos++] = 3 * upper[v][k] + r;
      }
    }
  }
  outer[N] = pos;
  pattern_ = Eigen::Map<const Eigen::SparseMatrix<double>>(N, N, pos, outer.data(), inner.data(),
                                                           zeros.data());
  pattern_.makeCompressed();

  slots_.resize(T.rows());
  for (int t = 0; t < T.rows(); ++t) {
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b <= a; ++b) {
        const int p = a * (a + 1) / 2 + b;
        const int ga = T(t, a), gb = T(t, b);
        const int grow = std::max(ga, gb), gcol = std::min(ga, gb);
        for (int k = 0; k < 3; ++k) {
          const int row = (a == b) ? 3 * grow + k : 3 * grow;
          const int s = findSlot(row, 3 * gcol + k);
          if (s < 0) throwInternal("TetHessianPattern: entry missing for tet " + std::to_string(t));
          slots_[t][3 * p + k] = s;
        }
      }
    }
  }
}

int TetHessianPattern::findSlot(int row, int col) const {
  if (row < col || col < 0 || row >= numDofs()) return -1;
  const int* begin = pattern_.innerIndexPtr() + pattern_.outerIndexPtr()[col];
  const int* end = pattern_.innerIndexPtr() + pattern_.outerIndexPtr()[col + 1];
  const int* it = std::lower_bound(begin, end, row);
  if (it == end || *it != row) return -1;
  return static_cast<int>(it - pattern_.innerIndexPtr());
}

void TetHessianPattern::addElementMatrix(int t, const Mat12& He, double* values) const {
  const auto& s = slots_[t];
  for (int a = 0; a < 4; ++a) {
    const int ga = T_(t, a);
    // Diagonal block: column k holds rows k..2.
    const int pd = a * (a + 1) / 2 + a;
    for (int k = 0; k < 3; ++k) {
      double* col = values + s[3 * pd + k];
      for (int i = k; i < 3; ++i) col[i - k] += He(3 * a + i, 3 * a + k);
    }
    for (int b = 0; b < a; ++b) {
      const int p = a * (a + 1) / 2 + b;
      // The stored block has rows of the vertex with the larger global index.
      const int r = (ga > T_(t, b)) ? a : b;
      const int c = (r == a) ? b : a;
      for (int k = 0; k < 3; ++k) {
        double* col = values + s[3 * p + k];
        col[0] += He(3 * r + 0, 3 * c + k);
        col[1] += He(3 * r + 1, 3 * c + k);
        col[2] += He(3 * r + 2, 3 * c + k);
      }
    }
  }
}

void TetHessianPattern::addElementScalarMatrix(int t, const Mat4& m, double* values) const {
  const auto& s = slots_[t];
  for (int a = 0; a < 4; ++a) {
    const int pd = a * (a + 1) / 2 + a;
    for (int k = 0; k < 3; ++k) values[s[3 * pd + k]] += m(a, a);
    for (int b = 0; b < a; ++b) {
      const int p = a * (a + 1) / 2 + b;
      for (int k = 0; k < 3; ++k) values[s[3 * p + k] + k] += m(a, b);
    }
  }
}

void TetHessianPattern::multiplySymmetric(const double* values, const Eigen::Ref<const VecX>& x,
                                          Eigen::Ref<VecX> y) const {
  const int N = numDofs();
  const int* outer = pattern_.outerIndexPtr();
  const int* inner = pattern_.innerIndexPtr();
  y.setZero();
  for (int j = 0; j < N; ++j) {
    const double xj = x[j];
    double acc = 0.0;
    int k = outer[j];
    // The first entry of each column is its diagonal.
    acc += values[k] * xj;
    for (++k; k < outer[j + 1]; ++k) {
      const int i = inner[k];
      y[i] += values[k] * xj;
      acc += values[k] * x[i];
    }
    y[j] += acc;
  }
}

}  // namespace skinbot::physics::fem
