#pragma once
/// Distance and inside tests against a closed triangle surface (CGAL AABB tree).
/// Implemented in mesh/remesh.cpp (the CGAL surface translation unit).
#include <memory>

#include "core/types.h"
#include "mesh/tri_mesh.h"

namespace skinbot::mesh {

/// Query structure built once for a surface; queries are const and thread-compatible.
class SurfaceDistance {
 public:
  /// mesh: closed triangle surface (m), kept by copy. Throws BadInput if it is empty.
  explicit SurfaceDistance(const TriMesh& mesh);
  ~SurfaceDistance();
  SurfaceDistance(SurfaceDistance&&) noexcept;
  SurfaceDistance& operator=(SurfaceDistance&&) noexcept;

  /// Unsigned distance from p (m) to the surface (m).
  [[nodiscard]] double distance(const Vec3& p) const;
  /// True if p lies strictly inside the closed surface.
  [[nodiscard]] bool inside(const Vec3& p) const;
  /// Signed depth (m): distance to the surface, positive inside, negative outside.
  [[nodiscard]] double depth(const Vec3& p) const;
  /// Closest surface point to p (m).
  [[nodiscard]] Vec3 closestPoint(const Vec3& p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace skinbot::mesh
