#pragma once
/// Tetrahedral meshes as VTK legacy (ASCII) unstructured grids, for ParaView and friends.
#include <string>
#include <utility>
#include <vector>

#include "core/types.h"
#include "mesh/tri_mesh.h"

namespace skinbot::io {

/// Named per-cell integer arrays (#T values each) and per-point double arrays (#V values).
using VtkCellInts = std::vector<std::pair<std::string, VecXi>>;
using VtkPointDoubles = std::vector<std::pair<std::string, VecX>>;

/// The text of a "# vtk DataFile Version 3.0" ASCII unstructured grid: POINTS (double,
/// 17 significant digits, so it reads back exactly), CELLS / CELL_TYPES (10 = VTK_TETRA,
/// vertex order as in mesh.T), then CELL_DATA and POINT_DATA SCALARS in the given order.
/// Array names must be non-empty without white space; sizes must match. Throws
/// Error(kBadInput) naming the array otherwise, or for an out-of-range vertex index.
/// Write it with io::writeFileAtomic.
std::string tetMeshToVtk(const TetMesh& mesh, const VtkCellInts& cell_arrays = {},
                         const VtkPointDoubles& point_arrays = {},
                         const std::string& title = "skinbot tet mesh");

}  // namespace skinbot::io
