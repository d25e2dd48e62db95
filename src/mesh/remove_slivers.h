#pragma once
/// Clean-up of rounding slivers: after exact booleans are rounded to doubles, points that
/// were distinct but ~1e-18 m apart leave needle triangles (one tiny edge) and caps (a vertex
/// almost on the opposite edge). Both are zero-area in double precision.
#include "mesh/tri_mesh.h"

namespace skinbot::mesh {

struct SliverReport {
  int collapsed_edges = 0;  ///< short edges merged into one vertex
  int flipped_edges = 0;    ///< longest edges of caps flipped
  int removed_faces = 0;    ///< faces dropped (collapsed to a repeated vertex)
};

/// Collapses edges shorter than tol_m (> 0; merging their end vertices, dropping faces that
/// lose a vertex) and flips the longest edge of every face whose height over it is below
/// tol_m (when the flip keeps the mesh manifold); unreferenced vertices are removed, the
/// others keep their order.
/// Keeps orientation. Meant for tolerances far below any feature size (e.g. 1e-9 of the
/// bounding box diagonal); a closed manifold mesh with isolated slivers stays closed manifold.
TriMesh removeSlivers(const TriMesh& mesh, double tol_m, SliverReport* report = nullptr);

/// Clean-up of a rounded exact boolean result that will be written as STL: vertices are
/// snapped to 32-bit floats (what the file keeps), then removeSlivers runs at 1e-6, 1e-5 and
/// 1e-4 of the bounding-box diagonal while zero-area faces remain, keeping a pass only if the
/// mesh stays closed and manifold and has fewer of them. Returns the zero-area faces left.
int cleanRoundedBoolean(TriMesh& mesh);

}  // namespace skinbot::mesh
