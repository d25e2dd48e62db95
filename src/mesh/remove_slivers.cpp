#include "mesh/remove_slivers.h"

#include <Eigen/Geometry>
#include <array>
#include <map>
#include <utility>
#include <vector>

#include "mesh/mesh_check.h"
#include "mesh/union_find.h"

namespace skinbot::mesh {

TriMesh removeSlivers(const TriMesh& m, double tol, SliverReport* report) {
  SliverReport rep;
  const int nv = m.numVertices();
  UnionFind merged(nv);
  auto P = [&](int v) -> Vec3 { return m.V.row(v).transpose(); };
  // 1. Needles: merge the ends of short edges (the lower index survives).
  for (int f = 0; f < m.numFaces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = m.F(f, k), b = m.F(f, (k + 1) % 3);
      if (a < b && (P(a) - P(b)).norm() < tol && merged.unite(a, b)) ++rep.collapsed_edges;
    }
  std::vector<std::array<int, 3>> faces;
  faces.reserve(static_cast<size_t>(m.numFaces()));
  for (int f = 0; f < m.numFaces(); ++f) {
    const std::array<int, 3> t = {merged.find(m.F(f, 0)), merged.find(m.F(f, 1)),
                                  merged.find(m.F(f, 2))};
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      ++rep.removed_faces;
      continue;
    }
    faces.push_back(t);
  }
  // 2. Caps: flip the longest edge of faces whose apex is within tol of it.
  std::map<std::pair<int, int>, int> edge_face;  // directed edge -> face
  for (size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k)
      edge_face[{faces[f][k], faces[f][(k + 1) % 3]}] = static_cast<int>(f);
  for (size_t f = 0; f < faces.size(); ++f) {
    const auto& t = faces[f];
    int k_long = 0;
    double l_long = -1;
    for (int k = 0; k < 3; ++k) {
      const double l = (P(t[(k + 1) % 3]) - P(t[k])).norm();
      if (l > l_long) l_long = l, k_long = k;
    }
    const int a = t[k_long], b = t[(k_long + 1) % 3], c = t[(k_long + 2) % 3];
    const double area2 = (P(b) - P(a)).cross(P(c) - P(a)).norm();
    if (!(l_long > 0) || area2 / l_long >= tol) continue;
    const auto it = edge_face.find({b, a});
    if (it == edge_face.end()) continue;
    const size_t g = static_cast<size_t>(it->second);
    int d = -1;
    for (int k = 0; k < 3; ++k)
      if (faces[g][k] != a && faces[g][k] != b) d = faces[g][k];
    if (d < 0 || d == c || edge_face.count({c, d}) || edge_face.count({d, c})) continue;
    for (const auto& e : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) edge_face.erase(e);
    for (int k = 0; k < 3; ++k) edge_face.erase({faces[g][k], faces[g][(k + 1) % 3]});
    faces[f] = {a, d, c};
    faces[g] = {d, b, c};
    for (const size_t h : {f, g})
      for (int k = 0; k < 3; ++k)
        edge_face[{faces[h][k], faces[h][(k + 1) % 3]}] = static_cast<int>(h);
    ++rep.flipped_edges;
  }
  // 3. Compact, keeping the vertex order.
  std::vector<int> id(static_cast<size_t>(nv), -1);
  for (const auto& t : faces)
    for (int v : t) id[static_cast<size_t>(v)] = 0;
  int n = 0;
  for (int& i : id)
    if (i == 0) i = n++;
  TriMesh r;
  r.V.resize(n, 3);
  for (int v = 0; v < nv; ++v)
    if (id[static_cast<size_t>(v)] >= 0) r.V.row(id[static_cast<size_t>(v)]) = m.V.row(v);
  r.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k)
      r.F(static_cast<Eigen::Index>(f), k) = id[static_cast<size_t>(faces[f][k])];
  if (report) *report = rep;
  return r;
}

int cleanRoundedBoolean(TriMesh& m) {
  m.V = m.V.cast<float>().cast<double>();
  MeshReport now = checkMesh(m);
  const double size = std::max((now.bbox_max - now.bbox_min).norm(), 1e-3);
  for (double tol = 1e-6 * size; tol <= 1e-4 * size * 1.001; tol *= 10) {
    if (now.degenerate_faces == 0 || !now.closed() || !now.manifold()) break;
    TriMesh cleaned = removeSlivers(m, tol);
    cleaned.V = cleaned.V.cast<float>().cast<double>();
    const MeshReport after = checkMesh(cleaned);
    if (after.closed() && after.manifold() && after.degenerate_faces < now.degenerate_faces) {
      m = std::move(cleaned);
      now = after;
    }
  }
  return now.degenerate_faces;
}

}  // namespace skinbot::mesh
