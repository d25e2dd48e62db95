#pragma once
/// Surface extraction of an implicit shape by marching tetrahedra.
#include <functional>
#include <vector>

#include "mesh/implicit_shape.h"
#include "mesh/tri_mesh.h"

namespace skinbot::mesh {

struct ImplicitMeshOptions {
  double cell_size_m = 0.005;  ///< grid spacing (m), > 0
  int smoothing_rounds = 3;    ///< tangential smoothing + projection rounds, >= 0
};

/// Meshes the zero level set of `shape` on a regular grid split into six tetrahedra per
/// cell (the Kuhn subdivision, conforming across cells), so the result is closed, edge-
/// and vertex-manifold and outward oriented by construction (no sign ambiguity as in
/// marching cubes). Vertices are then smoothed tangentially and projected back onto the
/// level set. Deterministic. Throws Error(kBadInput) if the shape is empty or the grid
/// would exceed 64 million nodes.
TriMesh meshImplicit(const ImplicitShape& shape, const ImplicitMeshOptions& options = {});

/// Values of a scalar field on a regular grid: node (i, j, k) at lo + h (i, j, k), stored
/// with i fastest. Negative inside.
struct ScalarGrid {
  Vec3 lo = Vec3::Zero();
  double h = 0;
  Eigen::Vector3i n = Eigen::Vector3i::Zero();  ///< nodes per axis
  std::vector<double> f;                        ///< n[0] n[1] n[2] values
  [[nodiscard]] int64_t index(int i, int j, int k) const {
    return (1LL * k * n[1] + j) * n[0] + i;
  }
  [[nodiscard]] Vec3 node(int i, int j, int k) const { return lo + h * Vec3(i, j, k); }
};

/// `field` sampled with spacing h (> 0) over [lo, hi] grown by 2 h on every side (so the
/// grid's boundary lies outside a shape within those bounds). Two threads; deterministic.
/// Throws Error(kBadInput) beyond 64 million nodes.
ScalarGrid sampleGrid(const std::function<double(const Vec3&)>& field, const Vec3& lo,
                      const Vec3& hi, double h);

/// The zero level set of a sampled field by marching tetrahedra (Kuhn subdivision): closed,
/// manifold and outward oriented by construction. Throws Error(kBadInput) if no node is inside.
TriMesh contourGrid(const ScalarGrid& grid);

/// `rounds` >= 0 sweeps of tangential smoothing with Newton projection onto the zero set of
/// `field` (gradient by central differences at 0.05 h); moves longer than h and moves that
/// would flip or collapse a face are skipped.
void smoothOnLevelSet(TriMesh& mesh, const std::function<double(const Vec3&)>& field, double h,
                      int rounds);

}  // namespace skinbot::mesh
