#pragma once
/// ElasticEnergy: total neo-Hookean strain energy of a tet mesh with per-tet materials, with its
/// gradient (internal forces) and a sparse, optionally PSD-projected Hessian (stiffness).
///
///   Psi(x) = sum_t V_t Psi_t(F_t(x))    (J)
///
/// x holds the deformed positions vertex-major: x(3 v + c), 3 #V entries (m, world frame).
/// The Hessian is assembled into the fixed lower-triangle pattern of a TetHessianPattern; the
/// element loops run on up to two threads over two fixed halves of the tets whose partial sums
/// are added in a fixed order, so results do not depend on the thread count.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "mesh/tri_mesh.h"
#include "physics/fem/neo_hookean.h"
#include "physics/fem/tet_elements.h"
#include "physics/fem/tet_sparsity.h"

namespace skinbot::physics::fem {

/// Energy of one tet V Psi(F) (J), with optional gradient and Hessian in its 12 vertex dofs.
///   material     energy density;  grad_N, rest_volume  from TetElements
///   x_local      4 by 3 deformed vertex positions (m)
///   gradient     if not null: 12 entries, dE/dx (N)
///   hessian      if not null: 12 by 12, d2E/dx2 (N/m), projected as `projection` says
/// Returns +infinity (and leaves gradient/hessian untouched) if det F <= 0.
double tetElasticEnergy(const NeoHookean& material, const Mat43& grad_N, double rest_volume,
                        const Mat43& x_local, Vec12* gradient, Mat12* hessian,
                        HessianProjection projection);

class ElasticEnergy {
 public:
  /// Scratch buffers for one caller (sized once; re-assembly does not allocate).
  struct Workspace {
    VecX gradient_half;                ///< gradient of the second half of the tets
    std::vector<double> hessian_half;  ///< Hessian values of the second half
  };

  ElasticEnergy() = default;
  /// Precomputes the elements and the Hessian pattern.
  ///   rest             rest mesh (positively oriented tets)
  ///   materials        >= 1 materials, each validated (message names "material i")
  ///   material_of_tet  #T indices into materials (empty: every tet uses materials[0]),
  ///                    e.g. a belly region at 15% of the body's Young's modulus
  ///   num_threads      1 or 2 threads for the element loops (same results either way)
  /// Throws Error(kBadInput) naming the tet or material at fault.
  ElasticEnergy(const TetMesh& rest, const std::vector<NeoHookeanMaterial>& materials,
                const std::vector<int>& material_of_tet, int num_threads = 2);

  [[nodiscard]] int numVertices() const { return num_vertices_; }
  [[nodiscard]] int numDofs() const { return 3 * num_vertices_; }
  [[nodiscard]] int numTets() const { return elements_.size(); }
  [[nodiscard]] const TetElements& elements() const { return elements_; }
  [[nodiscard]] const TetHessianPattern& hessianPattern() const { return pattern_; }
  /// Energy density object of tet t.
  [[nodiscard]] NeoHookean tetMaterial(int t) const { return NeoHookean(lame_[t]); }
  [[nodiscard]] Workspace makeWorkspace() const;

  /// Psi(x) (J); +infinity if any tet is inverted (det F <= 0).
  ///   x  3 #V deformed positions (m)
  [[nodiscard]] double value(const Eigen::Ref<const VecX>& x) const;

  /// Psi(x) and its gradient g = dPsi/dx (3 #V, N), optionally the Hessian.
  ///   gradient  resized to 3 #V if needed
  ///   hessian   if not null: a matrix with hessianPattern()'s pattern (copy pattern() once);
  ///             its values are overwritten with the lower triangle of d2Psi/dx2 (N/m)
  /// Throws Error(kNumerical) naming the lowest-numbered inverted tet if det F <= 0 anywhere.
  double evaluate(const Eigen::Ref<const VecX>& x, VecX& gradient,
                  Eigen::SparseMatrix<double>* hessian, HessianProjection projection,
                  Workspace& ws) const;

  /// Rest positions as a 3 #V vector.
  [[nodiscard]] VecX restPositions() const;

 private:
  struct ChunkResult;
  void evaluateChunk(const Eigen::Ref<const VecX>& x, int begin, int end, double* gradient,
                     double* hessian, HessianProjection projection, ChunkResult& out) const;

  int num_vertices_ = 0;
  int num_threads_ = 2;
  MatX4i T_;
  MatX3 rest_V_;
  TetElements elements_;
  std::vector<LameParameters> lame_;
  TetHessianPattern pattern_;
};

}  // namespace skinbot::physics::fem
