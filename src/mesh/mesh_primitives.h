#pragma once
/// Closed, outward-oriented triangle meshes of simple solids (box, cylinder, sphere, capsule),
/// placed by a frame. Used as tools for mesh booleans (mesh/mesh_boolean.h) and as parts.
#include "core/types.h"
#include "mesh/tri_mesh.h"

namespace skinbot::mesh {

/// A rigid placement: a point x_F given in the primitive's own frame F maps to
/// x_W = p_WF + R_WF x_F. R_WF is a rotation (orthonormal columns, det +1).
struct Frame {
  Mat3 R_WF = Mat3::Identity();
  Vec3 p_WF = Vec3::Zero();
  [[nodiscard]] Vec3 apply(const Vec3& x_F) const { return p_WF + R_WF * x_F; }
};

/// A frame at `origin` whose z axis is the unit vector `z_W` (x and y chosen
/// deterministically perpendicular to it). z_W must be non-zero (it is normalized).
Frame frameWithZAxis(const Vec3& origin, const Vec3& z_W);

/// A frame at `origin` with axes x_W and (the part of) y_W perpendicular to x_W; z = x × y.
/// x_W and y_W must be non-zero and not parallel.
Frame frameFromAxes(const Vec3& origin, const Vec3& x_W, const Vec3& y_W);

/// Box of edge lengths size_m (x, y, z in F, all > 0, m) centred on F's origin.
/// Returns 8 vertices and 12 outward triangles.
TriMesh makeBox(const Vec3& size_m, const Frame& frame = {});

/// Circular cylinder (prism on a regular `segments`-gon inscribed in the circle; segments
/// >= 3) of radius_m and length_m (> 0) along F's z axis, centred on F's origin.
/// Caps are fans around a centre vertex: 2 segments + 2 vertices, 4 segments triangles.
TriMesh makeCylinder(double radius_m, double length_m, int segments, const Frame& frame = {});

/// UV sphere of radius_m (> 0) centred on F's origin: `segments` (>= 3) around z and
/// `rings` (>= 2) from pole to pole; vertices lie on the sphere.
TriMesh makeSphere(double radius_m, int segments, int rings, const Frame& frame = {});

/// Capsule: a cylinder of radius_m and length_m (>= 0, the straight part) along F's z,
/// centred on F's origin, closed by hemispheres (rings_per_cap >= 1 latitude rings each).
TriMesh makeCapsule(double radius_m, double length_m, int segments, int rings_per_cap,
                    const Frame& frame = {});

/// The meshes side by side as one mesh (vertex indices of later meshes shifted).
/// No boolean: overlapping inputs stay overlapping.
TriMesh concatenateMeshes(const TriMesh& a, const TriMesh& b);

/// Mesh with every vertex moved by `t` (m).
TriMesh translatedMesh(const TriMesh& m, const Vec3& t);

}  // namespace skinbot::mesh
