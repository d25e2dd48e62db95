#include "physics/fem/mass.h"

#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "physics/fem/tet_elements.h"

namespace skinbot::physics::fem {
namespace {

VecX checkedVolumes(const TetMesh& mesh, const Eigen::Ref<const VecX>& tet_density,
                    const char* who) {
  if (tet_density.size() != mesh.numTets()) {
    throwBadInput(std::string(who) + ": tet_density has " + std::to_string(tet_density.size()) +
                  " entries, expected one per tet (" + std::to_string(mesh.numTets()) + ")");
  }
  for (int t = 0; t < mesh.numTets(); ++t) {
    if (!(tet_density(t) > 0.0) || !std::isfinite(tet_density(t))) {
      throwBadInput(std::string(who) + ": tet " + std::to_string(t) + " has density " +
                    std::to_string(tet_density(t)) + " kg/m^3, expected a finite value > 0");
    }
  }
  return precomputeTetElements(mesh).rest_volume;
}

}  // namespace

Mat4 consistentTetMass(double density_kg_m3, double volume_m3) {
  const double m = density_kg_m3 * volume_m3 / 20.0;
  Mat4 M = Mat4::Constant(m);
  M.diagonal().array() += m;
  return M;
}

VecX lumpedVertexMass(const TetMesh& mesh, const Eigen::Ref<const VecX>& tet_density) {
  const VecX vol = checkedVolumes(mesh, tet_density, "lumpedVertexMass");
  VecX m = VecX::Zero(mesh.numVertices());
  for (int t = 0; t < mesh.numTets(); ++t) {
    const double quarter = 0.25 * tet_density(t) * vol(t);
    for (int a = 0; a < 4; ++a) m(mesh.T(t, a)) += quarter;
  }
  return m;
}

Eigen::SparseMatrix<double> consistentMassMatrix(const TetMesh& mesh,
                                                 const Eigen::Ref<const VecX>& tet_density) {
  const VecX vol = checkedVolumes(mesh, tet_density, "consistentMassMatrix");
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<size_t>(mesh.numTets()) * 48);
  for (int t = 0; t < mesh.numTets(); ++t) {
    const Mat4 Me = consistentTetMass(tet_density(t), vol(t));
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b < 4; ++b) {
        for (int c = 0; c < 3; ++c) {
          triplets.emplace_back(3 * mesh.T(t, a) + c, 3 * mesh.T(t, b) + c, Me(a, b));
        }
      }
    }
  }
  const int N = 3 * mesh.numVertices();
  Eigen::SparseMatrix<double> M(N, N);
  M.setFromTriplets(triplets.begin(), triplets.end());
  return M;
}

Eigen::SparseMatrix<double> lumpedMassMatrix(const TetMesh& mesh,
                                             const Eigen::Ref<const VecX>& tet_density) {
  const VecX m = lumpedVertexMass(mesh, tet_density);
  const int N = 3 * mesh.numVertices();
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(N);
  for (int i = 0; i < N; ++i) triplets.emplace_back(i, i, m(i / 3));
  Eigen::SparseMatrix<double> M(N, N);
  M.setFromTriplets(triplets.begin(), triplets.end());
  return M;
}

}  // namespace skinbot::physics::fem
