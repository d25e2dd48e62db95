// The one CGAL translation unit of the skin molds: corefinement booleans on Epeck.
#include "design/fabrication/mold_booleans.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Surface_mesh.h>

#include <array>
#include <map>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/error.h"

namespace skinbot::design::fabrication {
namespace {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;
constexpr double kTinyEdge = 1e-9;  ///< m: far below any feature, far above rounding

Mesh toCgal(const TriMesh& m, const std::string& what) {
  Mesh out;
  std::vector<Mesh::Vertex_index> vid(static_cast<size_t>(m.numVertices()));
  for (int v = 0; v < m.numVertices(); ++v)
    vid[static_cast<size_t>(v)] = out.add_vertex(Kernel::Point_3(m.V(v, 0), m.V(v, 1), m.V(v, 2)));
  for (int f = 0; f < m.numFaces(); ++f) {
    const auto fi =
        out.add_face(vid[static_cast<size_t>(m.F(f, 0))], vid[static_cast<size_t>(m.F(f, 1))],
                     vid[static_cast<size_t>(m.F(f, 2))]);
    if (fi == Mesh::null_face())
      throwBadInput(what + ": face " + std::to_string(f) +
                    " makes the mesh non-manifold or misoriented (a closed 2-manifold expected)");
  }
  if (!CGAL::is_closed(out))
    throwBadInput(what + ": mesh of " + std::to_string(m.numFaces()) +
                  " faces is not closed (a closed solid expected)");
  return out;
}

TriMesh toTriMesh(const Mesh& m) {
  TriMesh out;
  out.V.resize(static_cast<Eigen::Index>(m.number_of_vertices()), 3);
  out.F.resize(static_cast<Eigen::Index>(m.number_of_faces()), 3);
  std::unordered_map<Mesh::Vertex_index, int> index;
  int k = 0;
  for (const Mesh::Vertex_index v : m.vertices()) {
    const Kernel::Point_3& p = m.point(v);
    out.V.row(k) << CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z());
    index[v] = k++;
  }
  int f = 0;
  for (const Mesh::Face_index fi : m.faces()) {
    int c = 0;
    for (const Mesh::Vertex_index v : CGAL::vertices_around_face(m.halfedge(fi), m))
      if (c < 3) out.F(f, c++) = index.at(v);
    if (c != 3) throwInternal("mesh boolean: output face with " + std::to_string(c) + " vertices");
    ++f;
  }
  return out;
}

/// Rounding exact intersection points to doubles can leave edges of ~1e-16 m (two exact
/// points a rounding step apart) and with them zero-area slivers. Collapses every edge
/// shorter than `tol` (m) and drops the faces that vanish; keeps the input if the result
/// would not be a closed, consistently oriented 2-manifold.
TriMesh collapseTinyEdges(const TriMesh& m, double tol) {
  std::vector<int> root(static_cast<size_t>(m.numVertices()));
  for (size_t v = 0; v < root.size(); ++v) root[v] = static_cast<int>(v);
  auto find = [&](int v) {
    while (root[static_cast<size_t>(v)] != v)
      v = root[static_cast<size_t>(v)] = root[static_cast<size_t>(root[static_cast<size_t>(v)])];
    return v;
  };
  bool any = false;
  for (int f = 0; f < m.numFaces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = m.F(f, k), b = m.F(f, (k + 1) % 3);
      if ((m.V.row(a) - m.V.row(b)).norm() >= tol) continue;
      const int ra = find(a), rb = find(b);
      if (ra != rb) root[static_cast<size_t>(std::max(ra, rb))] = std::min(ra, rb), any = true;
    }
  if (!any) return m;
  std::vector<std::array<int, 3>> faces;
  for (int f = 0; f < m.numFaces(); ++f) {
    const std::array<int, 3> t = {find(m.F(f, 0)), find(m.F(f, 1)), find(m.F(f, 2))};
    if (t[0] != t[1] && t[1] != t[2] && t[2] != t[0]) faces.push_back(t);
  }
  // Closed and oriented: every directed edge once, with its opposite.
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : faces)
    for (int k = 0; k < 3; ++k)
      directed[{t[static_cast<size_t>(k)], t[static_cast<size_t>((k + 1) % 3)]}]++;
  for (const auto& [e, n] : directed)
    if (n != 1 || !directed.count({e.second, e.first})) return m;
  std::vector<int> index(static_cast<size_t>(m.numVertices()), -1);
  int nv = 0;
  for (const auto& t : faces)
    for (const int v : t)
      if (index[static_cast<size_t>(v)] < 0) index[static_cast<size_t>(v)] = nv++;
  TriMesh out;
  out.V.resize(nv, 3);
  for (int v = 0; v < m.numVertices(); ++v)
    if (index[static_cast<size_t>(v)] >= 0) out.V.row(index[static_cast<size_t>(v)]) = m.V.row(v);
  out.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k)
      out.F(static_cast<Eigen::Index>(f), k) =
          index[static_cast<size_t>(faces[f][static_cast<size_t>(k)])];
  return out;
}

/// a := a op b (both corefined in place; b is consumed).
void apply(Mesh& a, Mesh& b, BooleanOp op, const std::string& what) {
  Mesh out;
  bool ok = false;
  switch (op) {
    case BooleanOp::kUnion:
      ok = PMP::corefine_and_compute_union(a, b, out);
      break;
    case BooleanOp::kDifference:
      ok = PMP::corefine_and_compute_difference(a, b, out);
      break;
    case BooleanOp::kIntersection:
      ok = PMP::corefine_and_compute_intersection(a, b, out);
      break;
  }
  if (!ok)
    throwNumerical(what +
                   ": CGAL corefinement could not build a manifold result (the solids may touch "
                   "along an edge or at a vertex only)");
  // Collapse the lazy-exact construction history so later steps stay fast.
  for (const Mesh::Vertex_index v : out.vertices()) CGAL::exact(out.point(v));
  a = std::move(out);
}

}  // namespace

TriMesh meshBoolean(const TriMesh& a, const TriMesh& b, BooleanOp op, const char* what) {
  Mesh ma = toCgal(a, std::string(what) + " (first operand)");
  Mesh mb = toCgal(b, std::string(what) + " (second operand)");
  apply(ma, mb, op, what);
  return collapseTinyEdges(toTriMesh(ma), kTinyEdge);
}

TriMesh meshBooleanChain(const TriMesh& base, const std::vector<BooleanStep>& steps,
                         const char* what) {
  Mesh acc = toCgal(base, std::string(what) + " (base)");
  for (size_t s = 0; s < steps.size(); ++s) {
    const std::string name = std::string(what) + " step " + std::to_string(s + 1);
    Mesh operand = toCgal(steps[s].operand, name);
    apply(acc, operand, steps[s].op, name);
  }
  return collapseTinyEdges(toTriMesh(acc), kTinyEdge);
}

}  // namespace skinbot::design::fabrication
