#pragma once
/// Smoothing of triangle surfaces before they are thickened into a skin: Taubin smoothing
/// for scanned bodies, and the local relaxation of vertices that no offset direction can
/// leave inward (spikes, valence-3 tips, pinches), which would invert any prism under them.
#include <span>

#include "mesh/tri_mesh.h"

namespace skinbot::mesh {

/// Taubin smoothing (lambda 0.5, mu -0.53, uniform weights), `iterations` >= 0 pairs of
/// steps: removes spikes and creases without shrinking the surface.
void taubinSmooth(TriMesh& mesh, int iterations);

/// A direction d that sees every plane of `face_normals` (unit, outward) from inside,
/// starting at `start` (unit) and tilted towards the worst face until min(d . n) >=
/// min_visibility (at most 20 tilts). Returns d; `min_dot` gets min(d . n) reached.
Vec3 visibleDirection(std::span<const Vec3> face_normals, const Vec3& start,
                      double min_visibility, double* min_dot = nullptr);

struct VisibilityRelaxReport {
  int rounds = 0;               ///< relaxation rounds run
  int relaxed_vertices = 0;     ///< distinct vertices moved
  int invisible_initial = 0;    ///< vertices without a visible direction at the start
  int invisible_final = 0;      ///< ... and at the end (0 unless max_rounds ran out)
  double max_move_m = 0;        ///< largest total displacement of a vertex
};

/// Moves every vertex whose faces no direction sees with min(d . n) >= min_visibility
/// (in (0, 1)) halfway towards the centroid of its neighbours, repeated (at most max_rounds
/// >= 0) until none is left. Connectivity is unchanged; other vertices do not move. A closed
/// manifold mesh stays closed manifold.
VisibilityRelaxReport relaxInvisibleVertices(TriMesh& mesh, double min_visibility = 0.3,
                                             int max_rounds = 20);

}  // namespace skinbot::mesh
