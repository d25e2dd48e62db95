#pragma once
/// Isotropic remeshing of a triangle surface (CGAL Polygon Mesh Processing).
///
/// Implemented in mesh/remesh.cpp, the CGAL translation unit for reshaping surfaces (it
/// also holds mesh/curve_skeleton.h, so CGAL's headers are compiled once).
#include "mesh/tri_mesh.h"

namespace skinbot::mesh {

/// Isotropic remeshing: split long edges, collapse short ones, flip to valence 6 and
/// relax tangentially, `iterations` rounds, so that edges approach `target_edge_m`.
///   mesh            closed triangle surface (m), consistently oriented; degenerate faces,
///                   duplicate faces and non-manifold vertices are repaired first (a vertex
///                   shared by two fans of faces is split into one vertex per fan)
///   target_edge_m   target edge length (m), > 0
///   iterations      remeshing rounds, >= 1
/// Output: V #V by 3 (m), F #F by 3 with the input's orientation. Deterministic.
/// Throws BadInput if the mesh is empty or cannot be made a polygon mesh.
TriMesh isotropicRemesh(const TriMesh& mesh, double target_edge_m, int iterations = 3);

/// Isotropic remeshing to about `faces` triangles (within roughly 15%): the edge length
/// is first estimated from the surface area (equilateral triangles), then corrected once
/// by the face count the first pass gave.
///   faces  target triangle count, >= 100
TriMesh remeshToFaceCount(const TriMesh& mesh, int faces);

}  // namespace skinbot::mesh
