#pragma once
/// Mesh intake: turns a user's triangle mesh into a closed, manifold, outward-oriented
/// surface that the design stage can use, or explains precisely why it cannot.
///
/// Repairs that do not change the shape (merging near-duplicate vertices, dropping
/// degenerate, duplicated and unreferenced elements, splitting non-manifold vertices,
/// consistent outward orientation, stitching coincident borders, filling small holes,
/// dropping tiny loose components, removing local self-intersections) are done and listed in the
/// report. Defects that would need a guess about the intended shape (large holes, edges shared by
/// three or more faces, zero thickness, widespread self-intersections, several comparable
/// components) throw Error(kBadInput) with a message naming the source, the defect and where it is.
#include <array>
#include <string>
#include <vector>

#include "mesh/mesh_check.h"
#include "mesh/tri_mesh.h"

namespace skinbot::mesh {

/// Thresholds of the intake. Lengths are relative to the bounding-box diagonal D of the
/// input, so they work in any unit.
struct IntakeOptions {
  /// Vertices closer than merge_tolerance_rel * D are merged. Range [0, 1e-2]; default 1e-6.
  double merge_tolerance_rel = 1e-6;
  /// Faces of area <= degenerate_area_rel * D^2 are degenerate (removed). Default 1e-14.
  double degenerate_area_rel = 1e-14;
  /// A hole is filled only when it has at most max_hole_edges boundary edges (default 16,
  /// >= 3) and its perimeter is at most max_hole_perimeter_rel * D (default 0.25).
  int max_hole_edges = 16;
  double max_hole_perimeter_rel = 0.25;
  /// A component other than the largest (by area) is dropped when its area is at most
  /// tiny_component_area_rel of the total area (default 0.03); otherwise several
  /// components are an error. (Removing self-intersections can cut a thin appendage
  /// loose: the cow's tail, 2.1% of its area, is dropped this way.)
  double tiny_component_area_rel = 0.03;
  /// The mesh is flat when its thinnest principal extent is at most
  /// min_thickness_rel * (its largest principal extent) (default 1e-3).
  double min_thickness_rel = 1e-3;
  /// The mesh encloses no volume when |volume| <= min_volume_rel * (bbox volume)
  /// (default 1e-4).
  double min_volume_rel = 1e-4;
  /// Self-intersections are repaired (CGAL autorefine_and_remove_self_intersections: the
  /// outer surface of the union is kept) when repair_self_intersections is set, the mesh
  /// is closed and the faces involved are at most max_self_intersection_faces_rel of all
  /// faces (default 0.05: a local overlap such as a tail touching a leg); otherwise they
  /// are an error (e.g. two bodies overlapping).
  bool repair_self_intersections = true;
  double max_self_intersection_faces_rel = 0.05;
  /// Fewest faces a closed body can have (default 4, a tetrahedron).
  int min_faces = 4;
};

/// One repair applied to the mesh, for the design report.
struct IntakeRepair {
  std::string what;  ///< e.g. "merged near-duplicate vertices"
  int count = 0;     ///< how many elements it touched (vertices, faces, holes ...)
  [[nodiscard]] std::string str() const { return what + ": " + std::to_string(count); }
};

/// What the intake did. Counts refer to the input as given.
struct IntakeReport {
  std::string source;  ///< the source name given to intakeMesh
  int input_vertices = 0, input_faces = 0;
  std::vector<IntakeRepair> repairs;  ///< only repairs with count > 0, in the order done
  MeshReport final_report;            ///< checkMesh of the result (watertight)
  double seconds = 0;                 ///< wall time of the intake
  /// Count of a repair by its `what` (0 when it was not needed).
  [[nodiscard]] int count(const std::string& what) const;
  /// One line per repair ("merged near-duplicate vertices: 3"), or "no repair needed".
  [[nodiscard]] std::vector<std::string> lines() const;
};

/// Names of the repairs, for IntakeReport::count.
namespace repair_names {
inline constexpr const char* kMergedVertices = "merged near-duplicate vertices";
inline constexpr const char* kDegenerateFaces = "removed degenerate faces";
inline constexpr const char* kDuplicateFaces = "removed duplicated faces";
inline constexpr const char* kUnreferencedVertices = "removed unreferenced vertices";
inline constexpr const char* kSplitVertices = "split non-manifold vertices";
inline constexpr const char* kFlippedFaces = "flipped faces to a consistent orientation";
inline constexpr const char* kReversedAll = "reversed all faces to point outward";
inline constexpr const char* kSelfIntersections = "removed self-intersecting face pairs";
inline constexpr const char* kStitchedEdges = "stitched coincident border edges";
inline constexpr const char* kFilledHoles = "filled small holes";
inline constexpr const char* kHoleFaces = "faces added in holes";
inline constexpr const char* kDroppedComponents = "dropped tiny components";
inline constexpr const char* kDroppedComponentFaces = "faces of dropped components";
}  // namespace repair_names

/// Repairs `mesh` in place (see the file comment) and returns what was done.
///   mesh         #V by 3 positions (any unit), #F by 3 indices; on success closed,
///                manifold, outward-oriented, free of self-intersections, one component,
///                vertices renumbered (no unreferenced ones).
///   source_name  names the input in messages (e.g. the file path).
/// Throws Error(kBadInput) naming source_name and the defect with its location (input
/// vertex indices are 0-based; coordinates in the input's unit). `mesh` is unspecified
/// after a throw.
IntakeReport intakeMesh(TriMesh& mesh, const IntakeOptions& options,
                        const std::string& source_name);

/// Triangulates the closed polyline `loop` (>= 3 points, m; first point not repeated) as a
/// minimal-area patch (CGAL's hole-filling triangulation, which needs no projection plane:
/// it handles loops that are not simple in any plane). Returns index triples into `loop`,
/// oriented so their summed area vector points along the loop's own (right-hand rule over
/// the loop order). Empty if none is found.
std::vector<std::array<int, 3>> triangulatePolyline(const std::vector<Vec3>& loop);

}  // namespace skinbot::mesh
