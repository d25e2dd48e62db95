#pragma once
/// Booleans of closed triangle meshes (CGAL Polygon Mesh Processing corefinement with exact
/// constructions): skinbot's one boolean module, used by the printed parts, the bracing
/// units, the part trimming and the skin molds.
///
/// Every operand must be closed, manifold, outward oriented (positive signed volume) and free
/// of self-intersections; these are checked and violations throw Error(kBadInput) naming the
/// operand. Results are rounded to doubles once, at the end: a chain of operations given to
/// applyBooleans stays exact between its steps. Results may be empty (no faces) when the
/// operands do not overlap (intersection) or the tool swallows the base (difference).
/// Rounding slivers (needles and caps thinner than 1e-9 of the result's bounding box
/// diagonal) are removed (mesh/remove_slivers.h) when that keeps the result closed,
/// manifold and oriented. A result that will be written as STL may still need
/// cleanRoundedBoolean (float precision).
#include <string>
#include <vector>

#include "core/types.h"
#include "mesh/tri_mesh.h"

namespace skinbot::mesh {

enum class BooleanOp { kUnion, kDifference, kIntersection };

/// One step of a chain: current = current (op) tool.
struct BooleanStep {
  BooleanOp op = BooleanOp::kUnion;
  TriMesh tool;      ///< closed, outward, not self-intersecting (m)
  std::string name;  ///< for error messages, e.g. "motor bay of front_left_knee"
};

/// a ∪ b, a \ b, a ∩ b.
TriMesh meshUnion(const TriMesh& a, const TriMesh& b);
TriMesh meshDifference(const TriMesh& a, const TriMesh& b);
TriMesh meshIntersection(const TriMesh& a, const TriMesh& b);

/// How applyBooleans checks its operands.
struct BooleanOptions {
  /// Reject an operand that intersects itself (exact predicates, O(n log n) per operand).
  /// Corefinement assumes none; a caller whose operands may carry tiny self-intersections away
  /// from where the tools cut (the skin molds' cap fans) turns this off and checks its results.
  bool check_self_intersections = true;
};

/// Applies steps in order to `base`, exactly, and rounds the result to doubles once.
/// `base_name` names the base in error messages. Throws Error(kBadInput) for an invalid
/// operand, Error(kNumerical) when CGAL cannot produce a closed result for a step.
TriMesh applyBooleans(const TriMesh& base, const std::vector<BooleanStep>& steps,
                      const std::string& base_name = "base", const BooleanOptions& options = {});

/// The part of closed `mesh` in the half space {x : (x - p_W) · n_W <= 0} (n_W non-zero,
/// not necessarily unit): the intersection with a box much larger than the mesh.
TriMesh clipToHalfSpace(const TriMesh& mesh, const Vec3& p_W, const Vec3& n_W);

/// True when two non-adjacent faces of `mesh` intersect (exact predicates).
bool selfIntersects(const TriMesh& mesh);

/// The faces of `mesh` (sorted, each once) that intersect a non-adjacent face (exact predicates).
std::vector<int> selfIntersectingFaces(const TriMesh& mesh);

}  // namespace skinbot::mesh
