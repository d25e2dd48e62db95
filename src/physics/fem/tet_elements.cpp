#include "physics/fem/tet_elements.h"

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "core/error.h"

namespace skinbot::physics::fem {

TetElements precomputeTetElements(const TetMesh& rest) {
  const int nv = rest.numVertices(), nt = rest.numTets();
  if (nt < 1) throwBadInput("precomputeTetElements: the tet mesh has no tets");
  TetElements e;
  e.rest_volume.resize(nt);
  e.Dm_inv.resize(nt);
  e.grad_N.resize(nt);
  for (int t = 0; t < nt; ++t) {
    Mat43 X;
    for (int a = 0; a < 4; ++a) {
      const int v = rest.T(t, a);
      if (v < 0 || v >= nv) {
        throwBadInput("precomputeTetElements: tet " + std::to_string(t) + " has vertex index " +
                      std::to_string(v) + ", expected 0 <= index < " + std::to_string(nv));
      }
      for (int b = 0; b < a; ++b) {
        if (rest.T(t, b) == v) {
          throwBadInput("precomputeTetElements: tet " + std::to_string(t) + " repeats vertex " +
                        std::to_string(v));
        }
      }
      X.row(a) = rest.V.row(v);
    }
    Mat3 Dm;
    double longest = 0.0;
    for (int k = 0; k < 3; ++k) Dm.col(k) = (X.row(k + 1) - X.row(0)).transpose();
    for (int a = 0; a < 4; ++a) {
      for (int b = a + 1; b < 4; ++b) longest = std::max(longest, (X.row(a) - X.row(b)).norm());
    }
    const double volume = Dm.determinant() / 6.0;
    if (!(volume > 0.0) || !std::isfinite(volume)) {
      throwBadInput("precomputeTetElements: tet " + std::to_string(t) + " (vertices " +
                    std::to_string(rest.T(t, 0)) + ", " + std::to_string(rest.T(t, 1)) + ", " +
                    std::to_string(rest.T(t, 2)) + ", " + std::to_string(rest.T(t, 3)) +
                    ") has rest volume " + std::to_string(volume) +
                    " m^3; expected > 0 (positive orientation, det[X1-X0, X2-X0, X3-X0] > 0)");
    }
    if (volume < 1e-12 * longest * longest * longest) {
      throwBadInput("precomputeTetElements: tet " + std::to_string(t) +
                    " is degenerate (rest volume " + std::to_string(volume) +
                    " m^3 with longest edge " + std::to_string(longest) + " m)");
    }
    const Mat3 Dinv = Dm.inverse();
    e.rest_volume(t) = volume;
    e.Dm_inv[t] = Dinv;
    e.grad_N[t].row(0) = -Dinv.colwise().sum();
    e.grad_N[t].bottomRows<3>() = Dinv;
  }
  return e;
}

Mat912 dFdxMatrix(const Mat43& grad_N) {
  // F(i, j) = sum_a x_a(i) grad_N(a, j)  =>  d vec(F)_(i + 3j) / d x_(3a + i) = grad_N(a, j)
  Mat912 B = Mat912::Zero();
  for (int a = 0; a < 4; ++a) {
    for (int j = 0; j < 3; ++j) {
      for (int i = 0; i < 3; ++i) B(i + 3 * j, 3 * a + i) = grad_N(a, j);
    }
  }
  return B;
}

}  // namespace skinbot::physics::fem
