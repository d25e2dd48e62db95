// CGAL corefinement behind mesh/mesh_boolean.h: skinbot's one exact-boolean translation unit
// (printed parts, bracing units, trimmed parts and skin molds). Keep CGAL includes here.
#include "mesh/mesh_boolean.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "core/error.h"
#include "mesh/mesh_check.h"
#include "mesh/mesh_primitives.h"
#include "mesh/remove_slivers.h"

namespace skinbot::mesh {
namespace {

using ExactKernel = CGAL::Exact_predicates_exact_constructions_kernel;
using ExactMesh = CGAL::Surface_mesh<ExactKernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

/// `m` as an exact surface mesh; `what` names it in the error for a face that cannot be added.
ExactMesh exactCopy(const TriMesh& m, const std::string& what) {
  ExactMesh sm;
  std::vector<ExactMesh::Vertex_index> vid(static_cast<size_t>(m.numVertices()));
  for (int i = 0; i < m.numVertices(); ++i)
    vid[static_cast<size_t>(i)] = sm.add_vertex(ExactKernel::Point_3(m.V(i, 0), m.V(i, 1), m.V(i, 2)));
  for (int f = 0; f < m.numFaces(); ++f) {
    const auto h =
        sm.add_face(vid[static_cast<size_t>(m.F(f, 0))], vid[static_cast<size_t>(m.F(f, 1))],
                    vid[static_cast<size_t>(m.F(f, 2))]);
    if (h == ExactMesh::null_face())
      throwBadInput(what + " face " + std::to_string(f) +
                    " cannot be added (non-manifold or repeated)");
  }
  return sm;
}

/// Checks the preconditions of corefinement on a double mesh and converts it.
ExactMesh toExact(const TriMesh& m, const std::string& name, const BooleanOptions& options) {
  const MeshReport rep = checkMesh(m, 0.0);
  if (!rep.closed() || !rep.manifold() || !rep.oriented() || !(rep.signed_volume_m3 > 0)) {
    std::string msg = "mesh boolean: operand '" + name +
                      "' must be closed, manifold and outward oriented; found:";
    for (const std::string& p : rep.problems()) msg += " " + p + ";";
    if (!(rep.signed_volume_m3 > 0)) msg += " signed volume <= 0 (inward or empty);";
    throwBadInput(msg);
  }
  ExactMesh sm = exactCopy(m, "mesh boolean: operand '" + name + "'");
  if (options.check_self_intersections && PMP::does_self_intersect(sm))
    throwBadInput("mesh boolean: operand '" + name + "' intersects itself");
  return sm;
}

TriMesh toDouble(ExactMesh& sm) {
  if (sm.has_garbage()) sm.collect_garbage();
  TriMesh m;
  m.V.resize(static_cast<Eigen::Index>(sm.number_of_vertices()), 3);
  m.F.resize(static_cast<Eigen::Index>(sm.number_of_faces()), 3);
  for (const auto v : sm.vertices()) {
    const auto& p = sm.point(v);
    const auto i = static_cast<Eigen::Index>(v.idx());
    m.V(i, 0) = CGAL::to_double(p.x());
    m.V(i, 1) = CGAL::to_double(p.y());
    m.V(i, 2) = CGAL::to_double(p.z());
  }
  Eigen::Index r = 0;
  for (const auto f : sm.faces()) {
    int k = 0;
    for (const auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
      if (k > 2) throwInternal("mesh boolean: non-triangular face in a corefinement result");
      m.F(r, k++) = static_cast<int>(v.idx());
    }
    ++r;
  }
  return m;
}

/// The exact result rounded to doubles. Rounding leaves needles and caps where exact points
/// were ~1e-18 m apart: they are removed (removeSlivers at 1e-9 of the bounding box
/// diagonal) unless that would open the mesh or make it non-manifold (then the rounded
/// mesh is returned as it is).
TriMesh roundToDoubles(ExactMesh& sm) {
  TriMesh m = toDouble(sm);
  if (m.numVertices() == 0) return m;
  const double diag = (m.V.colwise().maxCoeff() - m.V.colwise().minCoeff()).norm();
  TriMesh cleaned = removeSlivers(m, 1e-9 * diag);
  const MeshReport rep = checkMesh(cleaned, 0.0);
  if (rep.closed() && rep.manifold() && rep.oriented() && cleaned.numFaces() > 0) return cleaned;
  return m;
}

/// Collapses the lazy-exact construction history of every point (keeps chains fast).
void settle(ExactMesh& sm) {
  for (const auto v : sm.vertices()) (void)CGAL::exact(sm.point(v));
}

void applyStep(ExactMesh& cur, ExactMesh tool, BooleanOp op, const std::string& what) {
  ExactMesh out;
  bool ok = false;
  try {
    switch (op) {
      case BooleanOp::kUnion:
        ok = PMP::corefine_and_compute_union(cur, tool, out);
        break;
      case BooleanOp::kDifference:
        ok = PMP::corefine_and_compute_difference(cur, tool, out);
        break;
      case BooleanOp::kIntersection:
        ok = PMP::corefine_and_compute_intersection(cur, tool, out);
        break;
    }
  } catch (const std::exception& e) {
    // CGAL's corefinement throws (e.g. "Unauthorized intersections of constraints") when an
    // operand passes through itself where the other one cuts it.
    throwNumerical("mesh boolean: " + what + " failed inside CGAL's corefinement (" + e.what() +
                   "); it throws this where an operand passes through itself where the other "
                   "one cuts it");
  }
  if (!ok)
    throwNumerical("mesh boolean: " + what +
                   " has no closed manifold result (non-manifold contact between operands)");
  settle(out);
  cur = std::move(out);
}

}  // namespace

TriMesh applyBooleans(const TriMesh& base, const std::vector<BooleanStep>& steps,
                      const std::string& base_name, const BooleanOptions& options) {
  ExactMesh cur = toExact(base, base_name, options);
  for (size_t k = 0; k < steps.size(); ++k) {
    const BooleanStep& s = steps[k];
    const std::string name = s.name.empty() ? "step " + std::to_string(k) : s.name;
    if (cur.number_of_faces() == 0) {
      if (s.op == BooleanOp::kUnion) cur = toExact(s.tool, name, options);
      continue;  // empty minus / intersect anything is empty
    }
    applyStep(cur, toExact(s.tool, name, options), s.op,
              "step '" + name + "' on '" + base_name + "'");
  }
  return roundToDoubles(cur);
}

TriMesh meshUnion(const TriMesh& a, const TriMesh& b) {
  return applyBooleans(a, {{BooleanOp::kUnion, b, "b"}}, "a");
}
TriMesh meshDifference(const TriMesh& a, const TriMesh& b) {
  return applyBooleans(a, {{BooleanOp::kDifference, b, "b"}}, "a");
}
TriMesh meshIntersection(const TriMesh& a, const TriMesh& b) {
  return applyBooleans(a, {{BooleanOp::kIntersection, b, "b"}}, "a");
}

TriMesh clipToHalfSpace(const TriMesh& mesh, const Vec3& p_W, const Vec3& n_W) {
  if (!(n_W.norm() > 0)) throwBadInput("clipToHalfSpace: zero normal");
  if (mesh.numVertices() == 0) return mesh;
  const Vec3 lo = mesh.V.colwise().minCoeff().transpose();
  const Vec3 hi = mesh.V.colwise().maxCoeff().transpose();
  const Vec3 c = 0.5 * (lo + hi);
  const double s = 4.0 * ((hi - lo).norm() + (p_W - c).norm()) + 1e-3;
  const Vec3 n = n_W.normalized();
  // A cube of edge s whose +z face lies on the plane, covering the mesh's side.
  const Frame fr = frameWithZAxis(p_W - 0.5 * s * n, n);
  return applyBooleans(mesh, {{BooleanOp::kIntersection, makeBox(Vec3(s, s, s), fr), "half space"}},
                       "clipped mesh");
}


bool selfIntersects(const TriMesh& mesh) {
  return PMP::does_self_intersect(exactCopy(mesh, "selfIntersects"));
}

std::vector<int> selfIntersectingFaces(const TriMesh& mesh) {
  const ExactMesh sm = exactCopy(mesh, "selfIntersectingFaces");
  std::vector<std::pair<ExactMesh::Face_index, ExactMesh::Face_index>> pairs;
  PMP::self_intersections(faces(sm), sm, std::back_inserter(pairs));
  std::vector<int> out;
  for (const auto& [f, g] : pairs) out.push_back(static_cast<int>(f.idx())), out.push_back(static_cast<int>(g.idx()));
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace skinbot::mesh
