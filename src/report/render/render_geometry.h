#pragma once
/// CPU-side triangle geometry for the renderer (no OpenGL): unit primitives that are instanced
/// (sphere, cylinder, cone), smooth-shaded scene meshes, tubes along polylines and polygon fans.
/// All buffers use the vertex layout of GeometryBuffer.
#include <cstdint>
#include <vector>

#include "core/types.h"
#include "mesh/tri_mesh.h"

namespace skinbot::report::render {

/// Interleaved float vertices (position xyz, normal xyz, scalar) and 32-bit triangle indices.
struct GeometryBuffer {
  static constexpr int kFloatsPerVertex = 7;
  std::vector<float> vertices;
  std::vector<std::uint32_t> indices;

  [[nodiscard]] std::uint32_t numVertices() const {
    return static_cast<std::uint32_t>(vertices.size() / kFloatsPerVertex);
  }
  /// Appends one vertex and returns its index.
  std::uint32_t addVertex(const Vec3& p, const Vec3& n, double scalar = 0.0);
  void addTriangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    indices.insert(indices.end(), {a, b, c});
  }
};

/// Sphere of radius 1 at the origin: `slices` around z, `stacks` from pole to pole.
GeometryBuffer unitSphere(int slices, int stacks);

/// Cylinder of radius 1 along +z from z = 0 to z = 1, with flat end caps.
GeometryBuffer unitCylinder(int slices);

/// Cone with a base of radius 1 at z = 0 (closed by a disk) and its apex at (0, 0, 1).
GeometryBuffer unitCone(int slices);

/// Appends `mesh` with area-weighted vertex normals (in the mesh frame) and the per-vertex
/// scalar (empty: 0). Vertices without a non-degenerate incident face get normal +z.
void appendSmoothMesh(const TriMesh& mesh, const VecX& vertex_scalar, GeometryBuffer* out);

/// Appends a tube of radius `radius_m` around the polyline `points` (#P by 3, world frame),
/// with mitred joints (stretch capped at 3x) and `sides` vertices per ring; closed joins the
/// last point to the first. Consecutive duplicate points are skipped; fewer than 2 distinct
/// points append nothing. Ends are left open (the renderer caps them with spheres).
void appendTube(const MatX3& points, double radius_m, bool closed, int sides, GeometryBuffer* out);

/// Appends the fan triangulation of a planar polygon (#P by 3, P >= 3) around its vertex
/// centroid, shifted by lift_m along +z, with the polygon's (Newell) normal.
void appendPolygonFan(const MatX3& points, double lift_m, GeometryBuffer* out);

/// Affine map taking the unit cylinder/cone (radius 1, z in [0, 1]) to one of radius `radius`
/// from p0 to p1 (p0 != p1). Column-major homogeneous 4x4.
Mat4 segmentTransform(const Vec3& p0, const Vec3& p1, double radius);

/// Affine map taking the unit sphere to a sphere of `radius` at `center`.
Mat4 sphereTransform(const Vec3& center, double radius);

}  // namespace skinbot::report::render
