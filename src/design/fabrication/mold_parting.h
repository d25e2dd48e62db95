#pragma once
/// Where a skin mold is split in two (design/fabrication/skin_mold.cpp): the parting plane's
/// offset along the mold's axis, clear of every vertex and of the bands where a solid crosses
/// itself (CGAL's corefinement fails where a cut meets such faces).
#include <utility>
#include <vector>

#include "mesh/tri_mesh.h"

namespace skinbot::design::fabrication {

/// The parting plane's offset along `axis` (0, 1, 2): `want`, moved to the nearest place where
/// no vertex of `meshes` lies within `clearance` (m, >= 0) of the plane (a plane grazing
/// vertices makes the rounded boolean output carry zero-area slivers) and that lies outside
/// every band [a, b] of `avoid` by more than `clearance` (a point 2 clearance beside a band is
/// tried). `want` itself where no such place exists.
double partingOffset(const std::vector<const TriMesh*>& meshes, int axis, double want,
                     double clearance, const std::vector<std::pair<double, double>>& avoid);

/// The extents along `axis` of the faces of `m` that cross another face of `m`, overlapping
/// extents joined, ascending (empty when `m` does not intersect itself). Seen: a cap fan
/// crossing the piece's own skin where its seam loop is far from planar (the cow's rear torso
/// piece beside the tail).
std::vector<std::pair<double, double>> selfIntersectionBands(const TriMesh& m, int axis);

}  // namespace skinbot::design::fabrication
