#pragma once
/// Signed volumes of tetrahedra and of the solids closed triangle meshes bound: the one
/// triple-product routine of skinbot (mesh checks, mold and part volumes, tet orientation).
#include "core/types.h"
#include "mesh/tri_mesh.h"

namespace skinbot::mesh {

/// Signed volume (m³) of the tetrahedron (a, b, c, d), points in metres in any one frame:
/// det[b - a, c - a, d - a] / 6, positive when d lies on the side of triangle (a, b, c)
/// that its counter-clockwise normal points to (skinbot's tet orientation, see TetMesh).
double tetSignedVolume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Volume (m³) enclosed by a closed triangle mesh (V #V by 3 in m, F #F by 3): the sum of
/// the signed volumes of the tetrahedra (origin, face). Positive for an outward-oriented
/// closed mesh, negative for an inward one, 0 for no faces; on an open mesh it depends on
/// where the origin is.
double signedVolume(const TriMesh& mesh);

}  // namespace skinbot::mesh
