#include "design/fabrication/mold_parting.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/types.h"
#include "mesh/mesh_boolean.h"

namespace skinbot::design::fabrication {

double partingOffset(const std::vector<const TriMesh*>& meshes, int axis, double want,
                     double clearance, const std::vector<std::pair<double, double>>& avoid) {
  std::vector<double> c;
  for (const TriMesh* m : meshes)
    for (int v = 0; v < m->numVertices(); ++v) c.push_back(m->V(v, axis));
  std::sort(c.begin(), c.end());
  auto allowed = [&](double x) {
    for (const auto& [a, b] : avoid)
      if (x > a - clearance && x < b + clearance) return false;
    return true;
  };
  double best = want, best_shift = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < c.size(); ++i) {
    const double lo = c[i] + clearance, hi = c[i + 1] - clearance;
    if (lo > hi) continue;
    // The nearest point of the gap to `want`, else a gap point just beside an avoided band.
    std::vector<double> tries = {std::clamp(want, lo, hi)};
    for (const auto& [a, b] : avoid)
      for (const double e : {a - 2 * clearance, b + 2 * clearance})
        if (e >= lo && e <= hi) tries.push_back(e);
    for (const double x : tries)
      if (allowed(x) && std::abs(x - want) < best_shift) best_shift = std::abs(x - want), best = x;
  }
  return best;
}

std::vector<std::pair<double, double>> selfIntersectionBands(const TriMesh& m, int axis) {
  std::vector<std::pair<double, double>> bands;
  for (const int f : mesh::selfIntersectingFaces(m)) {
    const Vec3 x(m.V(m.F(f, 0), axis), m.V(m.F(f, 1), axis), m.V(m.F(f, 2), axis));
    bands.emplace_back(x.minCoeff(), x.maxCoeff());
  }
  std::sort(bands.begin(), bands.end());
  std::vector<std::pair<double, double>> merged;  // overlapping face extents joined
  for (const auto& b : bands)
    if (!merged.empty() && b.first <= merged.back().second)
      merged.back().second = std::max(merged.back().second, b.second);
    else
      merged.push_back(b);
  return merged;
}

}  // namespace skinbot::design::fabrication
