#include "mesh/surface_dilation.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

#include "core/error.h"
#include "mesh/mesh_distance.h"
#include "mesh/mesh_implicit.h"

namespace skinbot::mesh {

TriMesh dilateSurface(const TriMesh& mesh, double delta, double h, DilationReport* report) {
  if (mesh.numFaces() == 0) throwBadInput("dilateSurface: the mesh has no faces");
  if (!(delta > 0)) throwBadInput("dilateSurface: delta_m must be > 0");
  if (!(h > 0 && h <= 1.5 * delta))
    throwBadInput("dilateSurface: cell_m must be in (0, 1.5 delta_m] (got " + std::to_string(h) +
                  " for delta " + std::to_string(delta) + ")");
  const MeshDistance dist(mesh);
  const Vec3 lo = mesh.V.colwise().minCoeff().transpose() - Vec3::Constant(delta);
  const Vec3 hi = mesh.V.colwise().maxCoeff().transpose() + Vec3::Constant(delta);

  // Coarse distances (spacing 4 h) bound the fine ones: d is 1-Lipschitz, so a fine node
  // whose nearest coarse node is farther than delta + its offset needs no exact query.
  const double H = 4 * h;
  const ScalarGrid coarse =
      sampleGrid([&](const Vec3& p) { return dist.distance(p); }, lo, hi, H);
  ScalarGrid g;
  g.h = h;
  g.lo = coarse.lo;
  g.n = ((coarse.n.cast<double>().array() - 1) * 4).cast<int>() + 1;
  const long long total = 1LL * g.n[0] * g.n[1] * g.n[2];
  if (total > 64'000'000LL)
    throwBadInput("dilateSurface: grid of " + std::to_string(total) +
                  " nodes is too large; increase cell_m");
  g.f.resize(static_cast<size_t>(total));
  std::atomic<long long> queries{0};
  const double reach = 2 * std::sqrt(3.0) * h;  // fine node to its nearest coarse node, at most
  auto fill = [&](int k0, int k1) {
    long long q = 0;
    for (int k = k0; k < k1; ++k)
      for (int j = 0; j < g.n[1]; ++j)
        for (int i = 0; i < g.n[0]; ++i) {
          const int ci = (i + 2) / 4, cj = (j + 2) / 4, ck = (k + 2) / 4;
          const double dc = coarse.f[static_cast<size_t>(
              coarse.index(std::min(ci, coarse.n[0] - 1), std::min(cj, coarse.n[1] - 1),
                           std::min(ck, coarse.n[2] - 1)))];
          double d;
          if (dc - reach > delta + h) {
            d = dc - reach;  // a lower bound, farther than delta: only the sign matters here
          } else {
            d = dist.distance(g.node(i, j, k));
            ++q;
          }
          g.f[static_cast<size_t>(g.index(i, j, k))] = d - delta;
        }
    queries += q;
  };
  {
    std::thread t(fill, 0, g.n[2] / 2);
    fill(g.n[2] / 2, g.n[2]);
    t.join();
  }

  // Outside: the nodes farther than delta that the grid's corner reaches (6-connected).
  std::vector<char> outside(static_cast<size_t>(total), 0);
  std::vector<int64_t> stack = {0};
  if (!(g.f[0] > 0)) throwInternal("dilateSurface: the grid corner is within delta of the mesh");
  outside[0] = 1;
  while (!stack.empty()) {
    const int64_t id = stack.back();
    stack.pop_back();
    const int i = static_cast<int>(id % g.n[0]);
    const int j = static_cast<int>((id / g.n[0]) % g.n[1]);
    const int k = static_cast<int>(id / (1LL * g.n[0] * g.n[1]));
    const int nb[6][3] = {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k},
                          {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}};
    for (const auto& c : nb) {
      if (c[0] < 0 || c[1] < 0 || c[2] < 0 || c[0] >= g.n[0] || c[1] >= g.n[1] || c[2] >= g.n[2])
        continue;
      const int64_t nid = g.index(c[0], c[1], c[2]);
      if (outside[static_cast<size_t>(nid)] || !(g.f[static_cast<size_t>(nid)] > 0)) continue;
      outside[static_cast<size_t>(nid)] = 1;
      stack.push_back(nid);
    }
  }
  // Inside the solid (not reached, farther than delta): d + delta below zero. Every node not
  // reached stays clearly negative (contourGrid lifts near-zero values to +1e-9 h, which
  // would put a second surface where interior nodes lie exactly delta deep).
  for (size_t id = 0; id < g.f.size(); ++id)
    if (!outside[id]) g.f[id] = g.f[id] >= 0 ? -(g.f[id] + 2 * delta) : std::min(g.f[id], -1e-6 * h);

  TriMesh out = contourGrid(g);
  // Near the dilated surface every point is outside the solid: the field is d - delta.
  smoothOnLevelSet(out, [&](const Vec3& p) { return dist.distance(p) - delta; }, h, 3);
  if (report) {
    report->grid_nodes = total + static_cast<long long>(coarse.f.size());
    report->distance_queries = queries.load() + static_cast<long long>(coarse.f.size());
    report->cell_m = h;
  }
  return out;
}

}  // namespace skinbot::mesh
