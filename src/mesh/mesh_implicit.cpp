#include "mesh/mesh_implicit.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <thread>
#include <unordered_map>
#include <vector>

#include "core/error.h"

namespace skinbot::mesh {
namespace {

// The six tetrahedra of the Kuhn subdivision of a unit cell; corner c has offset
// (c & 1, (c >> 1) & 1, (c >> 2) & 1). Each is the path 0 -> e_a -> e_a + e_b -> 7.
constexpr std::array<std::array<int, 4>, 6> kKuhnTets = {{
    {0, 1, 3, 7},
    {0, 1, 5, 7},
    {0, 2, 3, 7},
    {0, 2, 6, 7},
    {0, 4, 5, 7},
    {0, 4, 6, 7},
}};

}  // namespace

ScalarGrid sampleGrid(const std::function<double(const Vec3&)>& field, const Vec3& lo_in,
                      const Vec3& hi_in, double h) {
  if (!(h > 0)) throwBadInput("implicit mesher: cell_size_m must be > 0");
  ScalarGrid g;
  g.h = h;
  g.lo = lo_in - Vec3::Constant(2 * h);
  const Vec3 hi = hi_in + Vec3::Constant(2 * h);
  g.n = ((hi - g.lo) / h).array().ceil().cast<int>() + 1;
  const long long total = 1LL * g.n[0] * g.n[1] * g.n[2];
  if (total > 64'000'000LL)
    throwBadInput("implicit mesher: grid of " + std::to_string(total) +
                  " nodes is too large; increase cell_size_m");
  g.f.resize(static_cast<size_t>(total));
  // Two threads over z-slabs; each value written once: deterministic.
  auto fill = [&](int k0, int k1) {
    for (int k = k0; k < k1; ++k)
      for (int j = 0; j < g.n[1]; ++j)
        for (int i = 0; i < g.n[0]; ++i)
          g.f[static_cast<size_t>(g.index(i, j, k))] = field(g.node(i, j, k));
  };
  std::thread t(fill, 0, g.n[2] / 2);
  fill(g.n[2] / 2, g.n[2]);
  t.join();
  return g;
}

TriMesh contourGrid(const ScalarGrid& grid) {
  const Eigen::Vector3i n = grid.n;
  const double h = grid.h;
  const long long total = 1LL * n[0] * n[1] * n[2];
  if (static_cast<long long>(grid.f.size()) != total)
    throwInternal("contourGrid: " + std::to_string(grid.f.size()) + " values for " +
                  std::to_string(total) + " nodes");
  if (total >= (1LL << 32)) throwInternal("implicit mesher: node index overflow");
  // Exact zeros would put surface vertices on grid nodes (degenerate faces).
  std::vector<double> f = grid.f;
  for (double& v : f)
    if (std::abs(v) < 1e-9 * h) v = 1e-9 * h;
  auto nodePos = [&](int64_t id) {
    const int i = static_cast<int>(id % n[0]);
    const int j = static_cast<int>((id / n[0]) % n[1]);
    const int k = static_cast<int>(id / (1LL * n[0] * n[1]));
    return grid.node(i, j, k);
  };

  std::unordered_map<uint64_t, int> edge_vertex;
  std::vector<Vec3> verts;
  std::vector<std::array<int, 3>> faces;
  auto vertexOn = [&](int64_t a, int64_t b) {
    if (a > b) std::swap(a, b);
    const uint64_t key = (static_cast<uint64_t>(a) << 32) ^ static_cast<uint64_t>(b);
    auto it = edge_vertex.find(key);
    if (it != edge_vertex.end()) return it->second;
    const double fa = f[static_cast<size_t>(a)], fb = f[static_cast<size_t>(b)];
    const double t = std::clamp(fa / (fa - fb), 0.02, 0.98);
    verts.push_back(nodePos(a) + t * (nodePos(b) - nodePos(a)));
    edge_vertex.emplace(key, static_cast<int>(verts.size()) - 1);
    return static_cast<int>(verts.size()) - 1;
  };
  auto emit = [&](int a, int b, int c, const Vec3& outward) {
    const Vec3 nrm = (verts[b] - verts[a]).cross(verts[c] - verts[a]);
    if (nrm.dot(outward) < 0) std::swap(b, c);
    faces.push_back({a, b, c});
  };

  for (int k = 0; k + 1 < n[2]; ++k)
    for (int j = 0; j + 1 < n[1]; ++j)
      for (int i = 0; i + 1 < n[0]; ++i) {
        int64_t corner[8];
        bool any_in = false, any_out = false;
        for (int c = 0; c < 8; ++c) {
          corner[c] = grid.index(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
          (f[static_cast<size_t>(corner[c])] < 0 ? any_in : any_out) = true;
        }
        if (!any_in || !any_out) continue;
        for (const auto& tet : kKuhnTets) {
          std::array<int64_t, 4> in{}, out{};
          int ni = 0, no = 0;
          for (int c : tet) {
            const int64_t id = corner[c];
            if (f[static_cast<size_t>(id)] < 0)
              in[ni++] = id;
            else
              out[no++] = id;
          }
          if (ni == 0 || no == 0) continue;
          Vec3 cin = Vec3::Zero(), cout = Vec3::Zero();
          for (int q = 0; q < ni; ++q) cin += nodePos(in[q]) / ni;
          for (int q = 0; q < no; ++q) cout += nodePos(out[q]) / no;
          const Vec3 outward = cout - cin;
          if (ni == 1 || no == 1) {
            const int64_t apex = ni == 1 ? in[0] : out[0];
            const auto& others = ni == 1 ? out : in;
            emit(vertexOn(apex, others[0]), vertexOn(apex, others[1]), vertexOn(apex, others[2]),
                 outward);
          } else {
            const int a = vertexOn(in[0], out[0]), b = vertexOn(in[0], out[1]);
            const int c = vertexOn(in[1], out[1]), d = vertexOn(in[1], out[0]);
            emit(a, b, c, outward);
            emit(a, c, d, outward);
          }
        }
      }
  if (faces.empty())
    throwBadInput("implicit shape has no interior at cell size " + std::to_string(h) + " m");

  TriMesh mesh;
  mesh.V.resize(static_cast<Eigen::Index>(verts.size()), 3);
  for (size_t v = 0; v < verts.size(); ++v) mesh.V.row(static_cast<Eigen::Index>(v)) = verts[v];
  mesh.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t t = 0; t < faces.size(); ++t)
    for (int c = 0; c < 3; ++c) mesh.F(static_cast<Eigen::Index>(t), c) = faces[t][c];
  return mesh;
}

void smoothOnLevelSet(TriMesh& mesh, const std::function<double(const Vec3&)>& field, double h,
                      int rounds) {
  // Tangential smoothing + projection onto the level set. A move is kept only if no
  // incident face flips or collapses, so the topology and orientation stay valid.
  const int nv = mesh.numVertices();
  std::vector<std::vector<int>> vf(static_cast<size_t>(nv));
  for (int t = 0; t < mesh.numFaces(); ++t)
    for (int c = 0; c < 3; ++c) vf[static_cast<size_t>(mesh.F(t, c))].push_back(t);
  auto faceNormal = [&](int t, const MatX3& V) {
    const Vec3 a = V.row(mesh.F(t, 0)), b = V.row(mesh.F(t, 1)), c = V.row(mesh.F(t, 2));
    return Vec3((b - a).cross(c - a));
  };
  // Gauss-Seidel order: each vertex sees its neighbours' latest positions, and a move
  // is reverted if any incident face would flip or collapse.
  for (int round = 0; round < rounds; ++round) {
    for (int v = 0; v < nv; ++v) {
      const auto& inc = vf[static_cast<size_t>(v)];
      Vec3 centroid = Vec3::Zero();
      Vec3 normal = Vec3::Zero();
      int cnt = 0;
      for (int t : inc) {
        normal += faceNormal(t, mesh.V);
        for (int c = 0; c < 3; ++c)
          if (mesh.F(t, c) != v) centroid += mesh.V.row(mesh.F(t, c)).transpose(), ++cnt;
      }
      if (cnt == 0 || normal.norm() == 0) continue;
      centroid /= cnt;
      normal.normalize();
      const Vec3 old = mesh.V.row(v).transpose();
      Vec3 p = old;
      const Vec3 d = centroid - p;
      p += d - d.dot(normal) * normal;
      for (int it = 0; it < 2; ++it) {
        const Vec3 g = centralGradient(field, p, 0.05 * h);
        const double g2 = g.squaredNorm();
        if (g2 < 1e-12) break;
        p -= field(p) * g / g2;
      }
      if ((p - old).norm() > h) continue;
      std::vector<Vec3> before;
      before.reserve(inc.size());
      for (int t : inc) before.push_back(faceNormal(t, mesh.V));
      mesh.V.row(v) = p;
      for (size_t q = 0; q < inc.size(); ++q) {
        const Vec3 n_new = faceNormal(inc[q], mesh.V);
        const Vec3& n_old = before[q];
        if (n_new.dot(n_old) <= 0.2 * n_old.norm() * n_new.norm() || n_new.norm() < 1e-4 * h * h) {
          mesh.V.row(v) = old;
          break;
        }
      }
    }
  }
}

TriMesh meshImplicit(const ImplicitShape& shape, const ImplicitMeshOptions& opt) {
  if (shape.primitives.empty()) throwBadInput("implicit shape has no primitives");
  if (!(opt.cell_size_m > 0)) throwBadInput("implicit mesher: cell_size_m must be > 0");
  Vec3 lo, hi;
  shape.bounds(lo, hi);
  const auto field = [&shape](const Vec3& p) { return shape.eval(p); };
  TriMesh mesh = contourGrid(sampleGrid(field, lo, hi, opt.cell_size_m));
  smoothOnLevelSet(mesh, field, opt.cell_size_m, opt.smoothing_rounds);
  return mesh;
}

}  // namespace skinbot::mesh
