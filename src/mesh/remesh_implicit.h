#pragma once
/// Isotropic surface remeshing of an implicit shape at a target edge length.
#include <array>

#include "mesh/implicit_shape.h"
#include "mesh/tri_mesh.h"

namespace skinbot::mesh {

struct RemeshOptions {
  double target_edge_length_m = 0.008;  ///< target edge length L (m), > 0
  /// If > 0: remesh once at target_edge_length_m, then again at L scaled by
  /// sqrt(vertices / target_vertices), so the result has about target_vertices vertices.
  int target_vertices = 0;
  /// Grid cell of the initial marching-tetrahedra mesh, as a multiple of L (> 0).
  double initial_cell_factor = 1.0;
  int iterations = 6;         ///< split / collapse / flip / relax rounds, >= 0
  int relaxation_rounds = 2;  ///< tangential relaxation + projection sweeps per round, >= 0
  int final_flip_rounds = 3;  ///< min-angle improving flip sweeps at the end, >= 0
  /// Flips and collapses are only done where the faces involved are within this angle of
  /// each other (degrees, (0, 90)), so sharp features (the sole rim) are not cut.
  double max_normal_change_deg = 25.0;
};

/// Quality of a triangle mesh.
struct TriQuality {
  double min_angle_deg = 0, max_angle_deg = 0;  ///< over all triangle corners
  double mean_min_angle_deg = 0;                ///< mean over triangles of their smallest angle
  /// Triangles by their smallest angle: bin k holds [10k, 10k + 10) degrees (k = 0..5).
  std::array<int, 6> min_angle_histogram{};
  double min_edge_m = 0, mean_edge_m = 0, max_edge_m = 0;
};

/// What remeshImplicit did.
struct RemeshReport {
  int initial_vertices = 0, initial_faces = 0;  ///< of the marching-tetrahedra mesh
  int splits = 0, collapses = 0, flips = 0;
  int crease_vertices = 0;   ///< vertices on the rim of a flat sole (shape.floor_z_m)
  double edge_length_m = 0;  ///< the target edge length L used for the result (m)
  TriQuality quality;        ///< of the result
};

/// Surface mesh of the zero level set of `shape` with edges near `target_edge_length_m`.
/// Starts from meshImplicit at cell size initial_cell_factor x L, then runs isotropic
/// remeshing (split edges > 4/3 L, collapse edges < 4/5 L with the link condition,
/// valence-improving flips, tangential relaxation with projection onto the level set) and
/// finally min-angle-improving flips. When `shape.floor_z_m` is set, vertices on the flat
/// sole stay on the plane and the sole's rim is kept as a crease (its vertices move along
/// it and are projected onto both the plane and the blended primitives).
/// With target_vertices set the whole procedure runs twice (the second time at the rescaled L).
/// Every operation keeps the mesh closed, manifold and outward oriented (a topology or
/// normal-flip test rejects it otherwise); the result is checked and an Error(kInternal)
/// thrown if it is not watertight. Deterministic (sequential, sorted edge order).
/// Output: V #V by 3 (m), F #F by 3 counter-clockwise seen from outside.
TriMesh remeshImplicit(const ImplicitShape& shape, const RemeshOptions& options = {},
                       RemeshReport* report = nullptr);

/// Angle and edge statistics of `mesh` (degenerate faces count as 0 degree angles).
TriQuality triangleQuality(const TriMesh& mesh);

/// The edge length (m) at which a near-equilateral mesh of a surface of area `area_m2`
/// has about `vertices` vertices (closed surface: F = 2V, face area sqrt(3)/4 L^2).
double edgeLengthForVertexCount(double area_m2, int vertices);

}  // namespace skinbot::mesh
