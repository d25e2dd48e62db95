#pragma once
/// Structured tetrahedral meshes for tests and benchmarks: an axis-aligned box and a sleeve
/// (hollow cylinder). All tets are positively oriented (det[v1-v0, v2-v0, v3-v0] > 0) and the
/// meshes are conforming (neighbouring cells share whole triangle faces).
#include "core/types.h"
#include "mesh/tri_mesh.h"

namespace skinbot::mesh {

/// How each hexahedral cell is split.
enum class CubeSplit {
  kFiveTets,  ///< 4 corner tets + 1 central tet, alternating by cell parity (conforming)
  kSixTets,   ///< Kuhn (Freudenthal) split along the cell's main diagonal
};

/// Box [lo, hi] (m) divided into nx by ny by nz cells.
///   lo < hi componentwise; nx, ny, nz >= 1
///   returns (nx+1)(ny+1)(nz+1) vertices, vertex (i, j, k) at index i + (nx+1) (j + (ny+1) k),
///   and 5 or 6 tets per cell
/// Throws Error(kBadInput) naming the bad argument.
[[nodiscard]] TetMesh makeTetBox(const Vec3& lo, const Vec3& hi, int nx, int ny, int nz,
                                 CubeSplit split = CubeSplit::kSixTets);

/// Sleeve: the hollow cylinder inner_radius <= r <= outer_radius, 0 <= z <= length around the
/// z axis (transform the vertices for another axis), with `segments` cells around,
/// `radial_layers` through the wall and `length_segments` along z, each cell Kuhn-split into 6
/// tets.
///   0 < inner_radius_m < outer_radius_m, length_m > 0 (m); segments >= 6, others >= 1
///   vertex (l, s, k) (layer, segment, length station) is at index
///   l + (radial_layers+1) (s + segments k), at radius r_l, angle 2 pi s / segments, z_k
/// Throws Error(kBadInput) naming the bad argument.
[[nodiscard]] TetMesh makeTetSleeve(double inner_radius_m, double outer_radius_m, double length_m,
                                    int segments, int radial_layers, int length_segments);

}  // namespace skinbot::mesh
