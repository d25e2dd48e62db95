#pragma once
/// TetHessianPattern: the fixed sparsity pattern of 3n by 3n matrices assembled from 12 by 12
/// tetrahedron blocks (stiffness, mass, system matrices), and the per-tet index map that lets
/// re-assembly add element values in place with no search and no allocation.
///
/// Degrees of freedom are vertex-major: dof 3 v + c is coordinate c (x, y, z) of vertex v.
/// Only the lower triangle (row >= column) is stored, the form SparseCholesky reads; use
/// multiplySymmetric() or Eigen's selfadjointView<Eigen::Lower>() for products.
/// Every vertex has its diagonal 3 by 3 block in the pattern, even one in no tet.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <vector>

#include "core/types.h"

namespace skinbot::physics::fem {

using Mat12 = Eigen::Matrix<double, 12, 12>;
using Vec12 = Eigen::Matrix<double, 12, 1>;

class TetHessianPattern {
 public:
  TetHessianPattern() = default;
  /// Builds the pattern from tet connectivity.
  ///   T  #T by 4 vertex indices in [0, num_vertices) (validated by the caller)
  TetHessianPattern(const MatX4i& T, int num_vertices);

  /// The pattern: 3n by 3n, compressed, lower triangle, all values 0. Copy it to get a matrix
  /// whose valuePtr() the add*() functions below can write into.
  [[nodiscard]] const Eigen::SparseMatrix<double>& pattern() const { return pattern_; }
  [[nodiscard]] int numDofs() const { return static_cast<int>(pattern_.rows()); }
  [[nodiscard]] int nonZeros() const { return static_cast<int>(pattern_.nonZeros()); }

  /// values[k] += the lower-triangle part of tet t's element matrix He (12 by 12, symmetric,
  /// rows and columns ordered [x0 y0 z0 x1 ... z3] for the tet's vertices T(t, 0..3)).
  ///   values  nonZeros() entries, aligned with pattern().valuePtr()
  void addElementMatrix(int t, const Mat12& He, double* values) const;
  /// values += m(a, b) I3 on the 3 by 3 block of vertex pair (a, b) of tet t (m symmetric 4 by 4),
  /// e.g. a consistent mass matrix.
  void addElementScalarMatrix(int t, const Mat4& m, double* values) const;
  /// Position of the diagonal entry (dof, dof) in the value array.
  [[nodiscard]] int diagonalSlot(int dof) const { return diagonal_slot_[dof]; }
  /// Position of entry (row, col) with row >= col, or -1 if it is not in the pattern (binary
  /// search; for set-up code, not inner loops).
  [[nodiscard]] int findSlot(int row, int col) const;

  /// y = A x for the symmetric A whose lower triangle is `values` on this pattern.
  ///   x, y  numDofs() entries (y is overwritten; x and y must not alias)
  void multiplySymmetric(const double* values, const Eigen::Ref<const VecX>& x,
                         Eigen::Ref<VecX> y) const;

 private:
  Eigen::SparseMatrix<double> pattern_;
  MatX4i T_;
  /// Per tet, for the 10 vertex pairs (a >= b, index a (a + 1) / 2 + b) and the 3 columns k of
  /// the block: the value position of the block's first stored row in that column.
  std::vector<std::array<int, 30>> slots_;
  std::vector<int> diagonal_slot_;
};

}  // namespace skinbot::physics::fem
