#pragma once
/// Generalized winding number of a triangle mesh: inside/outside queries for closed meshes.
#include "core/types.h"
#include "mesh/tri_mesh.h"

namespace skinbot::mesh {

/// Winding number of `mesh` (outward oriented) about point p (m): the sum of the signed
/// solid angles of its triangles over 4 pi (Van Oosterom-Strackee). For a closed mesh it is
/// 1 inside, 0 outside (k inside k nested shells), fractional only on the surface; for an
/// open mesh it degrades gracefully. O(#F) per query.
double windingNumber(const TriMesh& mesh, const Vec3& p);

/// windingNumber(mesh, p) > 0.5.
bool insideMesh(const TriMesh& mesh, const Vec3& p);

}  // namespace skinbot::mesh
