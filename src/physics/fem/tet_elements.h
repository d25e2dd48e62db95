#pragma once
/// Rest-shape precomputation for linear (4-node) tetrahedra.
///
/// For a tet with rest vertices X0..X3 and deformed vertices x0..x3:
///   Dm = [X1 - X0, X2 - X0, X3 - X0]   (rest edge matrix, 3 by 3, m)
///   Ds = [x1 - x0, x2 - x0, x3 - x0]   (deformed edge matrix)
///   F  = Ds Dm^-1 = sum_a x_a grad_N_a^T
/// where grad_N_a (row a of grad_N, 1/m) is the rest-space gradient of the linear shape function of
/// vertex a: rows 1..3 are the rows of Dm^-1 and row 0 is minus their sum. grad_N is the compact
/// form of dF/dx; dFdxMatrix() expands it to the explicit 9 by 12 matrix.
#include <Eigen/Core>
#include <vector>

#include "core/types.h"
#include "mesh/tri_mesh.h"

namespace skinbot::physics::fem {

using Mat43 = Eigen::Matrix<double, 4, 3>;
using Mat912 = Eigen::Matrix<double, 9, 12>;

/// Per-tet rest quantities for a whole mesh (index t = row of TetMesh::T).
struct TetElements {
  VecX rest_volume;           ///< #T rest volumes (m^3), all > 0
  std::vector<Mat3> Dm_inv;   ///< #T inverses of the rest edge matrices (1/m)
  std::vector<Mat43> grad_N;  ///< #T shape-function gradients (1/m), row a for vertex a
  [[nodiscard]] int size() const { return static_cast<int>(rest_volume.size()); }
};

/// Precomputes rest volume, Dm^-1 and grad_N for every tet of `rest`.
///   rest  TetMesh with #V >= 4, #T >= 1, indices in [0, #V)
/// Throws Error(kBadInput) naming the tet index when an index is out of range or repeated, and
/// when the rest volume is <= 0 (inverted) or degenerate (volume below 1e-12 of the cube of the
/// longest edge).
[[nodiscard]] TetElements precomputeTetElements(const TetMesh& rest);

/// Deformation gradient F = x_local^T grad_N.
///   x_local  4 by 3, row a = deformed position of vertex a (m);  grad_N  4 by 3 (1/m)
[[nodiscard]] inline Mat3 deformationGradient(const Mat43& x_local, const Mat43& grad_N) {
  return x_local.transpose() * grad_N;
}

/// Explicit dF/dx: vec(F) = dFdx * x, vec column-major (index i + 3 j for F(i, j)) and
/// x = [x0; x1; x2; x3] (12 entries, vertex-major).
[[nodiscard]] Mat912 dFdxMatrix(const Mat43& grad_N);

}  // namespace skinbot::physics::fem
