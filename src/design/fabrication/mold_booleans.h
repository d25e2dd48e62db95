#pragma once
/// Boolean operations (union, difference, intersection) of closed triangle meshes for the
/// skin molds, computed by CGAL's corefinement on an exact-constructions kernel and rounded
/// back to doubles. The only CGAL translation unit of src/design/fabrication.
#include <vector>

#include "mesh/tri_mesh.h"

namespace skinbot::design::fabrication {

enum class BooleanOp { kUnion, kDifference, kIntersection };

/// One step of a chain: result = result `op` operand.
struct BooleanStep {
  BooleanOp op = BooleanOp::kUnion;
  TriMesh operand;  ///< closed, manifold, outward, not self-intersecting
};

/// a `op` b. Inputs: closed, manifold, outward-oriented, not self-intersecting triangle
/// meshes (any units; metres here). Output: the boundary of the resulting solid, outward;
/// may have several components or be empty. Edges shorter than 1e-9 that rounding to
/// doubles leaves (with their zero-area slivers) are collapsed when that keeps the mesh a
/// closed oriented 2-manifold. Throws Error(kBadInput) naming `what` when
/// an input is not closed or not a 2-manifold, Error(kNumerical) when CGAL cannot build a
/// manifold output (e.g. two solids touching along an edge only).
TriMesh meshBoolean(const TriMesh& a, const TriMesh& b, BooleanOp op, const char* what = "boolean");

/// ((base op_1 m_1) op_2 m_2) ...: the intermediate results stay exact (no rounding
/// between steps); only the final result is rounded to doubles. Same preconditions and
/// errors as meshBoolean for base and every operand.
TriMesh meshBooleanChain(const TriMesh& base, const std::vector<BooleanStep>& steps,
                         const char* what = "boolean chain");

}  // namespace skinbot::design::fabrication
