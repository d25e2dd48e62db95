#pragma once
/// Distance queries against a closed triangle surface (an AABB tree behind a pimpl).
#include <memory>

#include "mesh/tri_mesh.h"

namespace skinbot::mesh {

/// Unsigned and signed distance, closest point and inside test for one closed triangle
/// mesh: skinbot's one surface-distance class. Sign convention (as ImplicitShape's and
/// ScalarGrid's): negative inside, positive outside. The mesh is copied; queries are const
/// and thread-safe. Units are those of the mesh (metres in skinbot).
class MeshDistance {
 public:
  /// Builds the tree. mesh: #V by 3, #F by 3 (>= 1 face); a vertex shared by several fans of
  /// faces (a raw scan's pinch) is split, face orientation does not matter (the inside test
  /// is ray parity). The inside test assumes the mesh is closed; on an open mesh it is not
  /// meaningful. Throws Error(kBadInput) on an empty mesh, an out-of-range index, a face
  /// repeating a vertex or an edge shared by three or more faces.
  explicit MeshDistance(const TriMesh& mesh);
  ~MeshDistance();
  MeshDistance(MeshDistance&&) noexcept;
  MeshDistance& operator=(MeshDistance&&) noexcept;
  MeshDistance(const MeshDistance&) = delete;
  MeshDistance& operator=(const MeshDistance&) = delete;

  /// Distance to the surface, negative inside. Sign from inside().
  [[nodiscard]] double signedDistance(const Vec3& p) const;
  /// Distance to the surface (>= 0).
  [[nodiscard]] double distance(const Vec3& p) const;
  /// Closest point on the surface; `face` (optional) receives its face index.
  [[nodiscard]] Vec3 closestPoint(const Vec3& p, int* face = nullptr) const;
  /// True when p is strictly inside: ray parity with exact predicates (CGAL
  /// Side_of_triangle_mesh, fixed-seed ray directions, so deterministic). Points on the
  /// surface count as outside.
  [[nodiscard]] bool inside(const Vec3& p) const;
  /// signedDistance of each row of P (#P by 3) -> #P. Uses up to `threads` threads
  /// (>= 1; each point's result does not depend on the thread count).
  [[nodiscard]] VecX signedDistances(const MatX3& P, int threads = 2) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace skinbot::mesh
