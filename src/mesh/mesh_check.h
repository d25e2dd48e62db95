#pragma once
/// Topological and geometric checks of a triangle surface mesh.
#include <string>
#include <vector>

#include "mesh/tri_mesh.h"

namespace skinbot::mesh {

/// What a surface mesh is and is not. All counts are exact.
struct MeshReport {
  int vertices = 0, faces = 0, edges = 0;
  int boundary_edges = 0;        ///< edges with one incident face (holes)
  int nonmanifold_edges = 0;     ///< edges with more than two incident faces
  int nonmanifold_vertices = 0;  ///< vertices whose incident faces form more than one fan
  int misoriented_edges = 0;     ///< interior edges whose two faces traverse it the same way
  int degenerate_faces = 0;      ///< zero-area faces or faces with a repeated vertex
  int unreferenced_vertices = 0;
  int components = 0;            ///< connected components (by shared edges)
  int euler_characteristic = 0;  ///< V - E + F over referenced vertices
  double signed_volume_m3 = 0;   ///< > 0 for outward-oriented closed meshes
  double area_m2 = 0;
  Vec3 bbox_min = Vec3::Zero(), bbox_max = Vec3::Zero();

  [[nodiscard]] bool closed() const { return boundary_edges == 0; }
  [[nodiscard]] bool manifold() const {
    return nonmanifold_edges == 0 && nonmanifold_vertices == 0;
  }
  [[nodiscard]] bool oriented() const { return misoriented_edges == 0; }
  /// Closed, manifold, consistently and outward oriented, no degenerate faces.
  [[nodiscard]] bool watertight() const {
    return closed() && manifold() && oriented() && degenerate_faces == 0 && signed_volume_m3 > 0;
  }
  /// Human-readable list of the problems found (empty when watertight).
  [[nodiscard]] std::vector<std::string> problems() const;
};

/// Analyses `mesh`. `degenerate_area` is the area (m²) at or below which a face counts
/// as degenerate.
MeshReport checkMesh(const TriMesh& mesh, double degenerate_area = 1e-14);

}  // namespace skinbot::mesh
