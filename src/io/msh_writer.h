#pragma once
/// Gmsh MSH output of a tetrahedral mesh, ASCII, format 4.1 (default) or 2.2.
///   4.1: $MeshFormat "4.1 0 8", $PhysicalNames (when regions are given), $Entities with
///        one volume entity per region (tag = region id + 1, physical tag = region id + 1),
///        one $Nodes block (all nodes, classified on the first volume entity), one
///        $Elements block of 4-node tetrahedra (type 4) per region.
///   2.2: $MeshFormat "2.2 0 8", $PhysicalNames, $Nodes, $Elements with tags
///        "2 <physical> <elementary>" (both region id + 1).
/// Node and element tags are 1-based row numbers of TetMesh::V and TetMesh::T. Gmsh's
/// tetrahedron node order equals skinbot's (positive orientation), so tets are written
/// as they are.
#include <filesystem>
#include <string>
#include <vector>

#include "mesh/tri_mesh.h"

namespace skinbot::io {

enum class MshVersion { k41, k22 };

struct MshOptions {
  MshVersion version = MshVersion::k41;
  /// Name of region r is region_names[r] when given, else "region_<r>".
  std::vector<std::string> region_names;
};

/// Serialises `mesh` as MSH text.
///   mesh    V #V by 3 (m), T #T by 4 (>= 1 tet, indices in range)
///   region  empty (everything in region 0) or #T region ids >= 0
/// Throws Error(kBadInput) on out-of-range indices, a region vector of the wrong size or
/// a negative region id.
std::string tetMeshToMsh(const TetMesh& mesh, const VecXi& region = VecXi(),
                         const MshOptions& options = {});

/// Writes tetMeshToMsh(...) to `path` atomically (writeFileAtomic). Throws Error(kIo).
void writeMsh(const std::filesystem::path& path, const TetMesh& mesh, const VecXi& region = VecXi(),
              const MshOptions& options = {});

}  // namespace skinbot::io
