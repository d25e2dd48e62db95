#include "mesh/mesh_check.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <unordered_map>

#include "mesh/signed_volume.h"
#include "mesh/union_find.h"

namespace skinbot::mesh {
namespace {

uint64_t edgeKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<uint64_t>(a) << 32) | static_cast<uint32_t>(b);
}

}  // namespace

std::vector<std::string> MeshReport::problems() const {
  std::vector<std::string> out;
  if (faces == 0) out.push_back("mesh has no faces");
  if (boundary_edges)
    out.push_back("open boundary of " + std::to_string(boundary_edges) + " edges");
  if (nonmanifold_edges)
    out.push_back(std::to_string(nonmanifold_edges) + " non-manifold edges (more than two faces)");
  if (nonmanifold_vertices)
    out.push_back(std::to_string(nonmanifold_vertices) + " non-manifold vertices");
  if (misoriented_edges)
    out.push_back(std::to_string(misoriented_edges) + " edges with inconsistent face orientation");
  if (degenerate_faces)
    out.push_back(std::to_string(degenerate_faces) + " degenerate (zero-area) faces");
  if (closed() && oriented() && signed_volume_m3 <= 0)
    out.push_back("faces point inward (signed volume " + std::to_string(signed_volume_m3) +
                  " m^3)");
  return out;
}

MeshReport checkMesh(const TriMesh& m, double degenerate_area) {
  MeshReport r;
  r.vertices = m.numVertices();
  r.faces = m.numFaces();
  if (r.vertices > 0) {
    r.bbox_min = m.V.colwise().minCoeff().transpose();
    r.bbox_max = m.V.colwise().maxCoeff().transpose();
  }
  // Edge -> (count, orientation sum): +1 when traversed a->b with a<b, -1 otherwise.
  struct EdgeInfo {
    int count = 0;
    int forward = 0;
    int backward = 0;
  };
  std::unordered_map<uint64_t, EdgeInfo> edges;
  edges.reserve(static_cast<size_t>(r.faces) * 2);
  std::vector<char> used(static_cast<size_t>(r.vertices), 0);
  UnionFind uf(std::max(r.faces, 1));
  std::unordered_map<uint64_t, int> first_face;
  for (int f = 0; f < r.faces; ++f) {
    const int i0 = m.F(f, 0), i1 = m.F(f, 1), i2 = m.F(f, 2);
    const Vec3 a = m.V.row(i0), b = m.V.row(i1), c = m.V.row(i2);
    const Vec3 n = (b - a).cross(c - a);
    r.area_m2 += 0.5 * n.norm();
    r.signed_volume_m3 += tetSignedVolume(Vec3::Zero(), a, b, c);
    if (i0 == i1 || i1 == i2 || i0 == i2 || 0.5 * n.norm() <= degenerate_area) ++r.degenerate_faces;
    const int idx[3] = {i0, i1, i2};
    for (int k = 0; k < 3; ++k) {
      used[static_cast<size_t>(idx[k])] = 1;
      const int u = idx[k], v = idx[(k + 1) % 3];
      if (u == v) continue;
      const uint64_t key = edgeKey(u, v);
      EdgeInfo& e = edges[key];
      ++e.count;
      (u < v ? e.forward : e.backward)++;
      auto [it, inserted] = first_face.emplace(key, f);
      if (!inserted) uf.unite(f, it->second);
    }
  }
  r.edges = static_cast<int>(edges.size());
  for (const auto& [key, e] : edges) {
    if (e.count == 1)
      ++r.boundary_edges;
    else if (e.count > 2)
      ++r.nonmanifold_edges;
    else if (e.forward != 1 || e.backward != 1)
      ++r.misoriented_edges;
  }
  int referenced = 0;
  for (char u : used) referenced += u;
  r.unreferenced_vertices = r.vertices - referenced;
  r.euler_characteristic = referenced - r.edges + r.faces;
  std::vector<char> root_seen(static_cast<size_t>(std::max(r.faces, 1)), 0);
  for (int f = 0; f < r.faces; ++f) {
    const int root = uf.find(f);
    if (!root_seen[root]) root_seen[root] = 1, ++r.components;
  }
  // Vertex manifoldness: the faces around a vertex must form one fan (connected through
  // edges incident to the vertex).
  std::vector<std::vector<int>> vf(static_cast<size_t>(r.vertices));
  for (int f = 0; f < r.faces; ++f)
    for (int k = 0; k < 3; ++k) vf[static_cast<size_t>(m.F(f, k))].push_back(f);
  for (int v = 0; v < r.vertices; ++v) {
    const auto& fs = vf[static_cast<size_t>(v)];
    if (fs.size() < 2) continue;
    // Union faces around v that share an edge (v, w).
    std::unordered_map<int, int> other_to_face;
    UnionFind fan(static_cast<int>(fs.size()));
    for (size_t i = 0; i < fs.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        const int w = m.F(fs[i], k);
        if (w == v) continue;
        auto [it, inserted] = other_to_face.emplace(w, static_cast<int>(i));
        if (!inserted) fan.unite(static_cast<int>(i), it->second);
      }
    int fans = 0;
    for (size_t i = 0; i < fs.size(); ++i)
      fans += (fan.find(static_cast<int>(i)) == static_cast<int>(i));
    if (fans > 1) ++r.nonmanifold_vertices;
  }
  return r;
}

}  // namespace skinbot::mesh
