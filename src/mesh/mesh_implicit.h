#pragma once
/// Surface extraction of an implicit shape by marching tetrahedra.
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

}  // namespace skinbot::mesh
