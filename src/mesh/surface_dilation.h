#pragma once
/// Dilation of a closed surface: the boundary of all points within a distance of its solid.
/// Gives thin sheets (a scan's ears, a tail tip) a thickness of at least twice that distance
/// and rounds every edge, so a skin of that thickness can follow them.
#include "mesh/tri_mesh.h"

namespace skinbot::mesh {

struct DilationReport {
  long long grid_nodes = 0;       ///< nodes of the sampling grid
  long long distance_queries = 0;  ///< exact distance queries (the rest bounded from a coarse grid)
  double cell_m = 0;              ///< grid spacing used
};

/// The outer boundary of {p : dist(p, solid of `mesh`) <= delta_m} as a closed, manifold,
/// outward-oriented surface (the level set of the unsigned distance, contoured by marching
/// tetrahedra on a grid of spacing cell_m, then smoothed onto the level set). `mesh` must be
/// closed and outward oriented; delta_m > 0; cell_m in (0, 1.5 delta_m] (the inside is told
/// from the outside by a flood fill from the grid's corner through nodes farther than delta_m,
/// which the band of nodes within delta_m blocks only while cell_m < 2 delta_m). Cavities are
/// filled. Deterministic. Throws Error(kBadInput) on bad arguments or a grid over 64 million nodes.
TriMesh dilateSurface(const TriMesh& mesh, double delta_m, double cell_m,
                      DilationReport* report = nullptr);

}  // namespace skinbot::mesh
