#include "design/flat_soles.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>

#include "core/error.h"

namespace skinbot::design {
namespace {

uint64_t edgeKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<uint64_t>(a) << 32) | static_cast<uint32_t>(b);
}


/// The foot (index into feet) nearest to each vertex horizontally, -1 beyond max distance.
std::vector<int> footOfVertex(const TriMesh& m, const RobotSpec& robot,
                              const std::vector<int>& feet, double max_distance_m) {
  std::vector<int> out(static_cast<size_t>(m.numVertices()), -1);
  for (int v = 0; v < m.numVertices(); ++v) {
    double best = std::numeric_limits<double>::infinity();
    int arg = -1;
    for (size_t k = 0; k < feet.size(); ++k) {
      const Vec3 tip = robot.links[static_cast<size_t>(feet[k])].endW();
      const double d = std::hypot(m.V(v, 0) - tip.x(), m.V(v, 1) - tip.y());
      if (d < best) best = d, arg = static_cast<int>(k);
    }
    if (best <= max_distance_m) out[static_cast<size_t>(v)] = arg;
  }
  return out;
}

/// RMS horizontal distance of the vertices from their centroid (m).
double rmsRadius(const TriMesh& m, const std::vector<int>& vs) {
  if (vs.empty()) return 0;
  double cx = 0, cy = 0;
  for (int v : vs) cx += m.V(v, 0), cy += m.V(v, 1);
  cx /= static_cast<double>(vs.size()), cy /= static_cast<double>(vs.size());
  double s = 0;
  for (int v : vs) s += std::pow(m.V(v, 0) - cx, 2) + std::pow(m.V(v, 1) - cy, 2);
  return std::sqrt(s / static_cast<double>(vs.size()));
}

/// Vertices per patch (centre, 4 quadrants) of the split findSolePatches makes.
std::array<int, 5> patchCounts(const TriMesh& m, const std::vector<int>& vs,
                               double centre_fraction) {
  std::array<int, 5> n{};
  if (vs.empty()) return n;
  double cx = 0, cy = 0;
  for (int v : vs) cx += m.V(v, 0), cy += m.V(v, 1);
  cx /= static_cast<double>(vs.size()), cy /= static_cast<double>(vs.size());
  const double rc = centre_fraction * rmsRadius(m, vs);
  for (int v : vs) {
    const double dx = m.V(v, 0) - cx, dy = m.V(v, 1) - cy;
    int p = 0;
    if (std::hypot(dx, dy) > rc) p = dx >= 0 ? (dy >= 0 ? 1 : 4) : (dy >= 0 ? 2 : 3);
    ++n[static_cast<size_t>(p)];
  }
  return n;
}

std::string fmt(const char* f, double x) {
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

}  // namespace

int refineFaces(TriMesh& m, const std::vector<int>& red_faces) {
  const int nf = m.numFaces(), nv = m.numVertices();
  std::vector<char> red(static_cast<size_t>(nf), 0);
  std::set<uint64_t> split;
  auto markRed = [&](int f) {
    red[static_cast<size_t>(f)] = 1;
    for (int k = 0; k < 3; ++k) split.insert(edgeKey(m.F(f, k), m.F(f, (k + 1) % 3)));
  };
  for (int f : red_faces) {
    if (f < 0 || f >= nf) throwBadInput("refineFaces: face " + std::to_string(f) + " out of range");
    markRed(f);
  }
  // Closure: a face with two or more split edges is split as red.
  for (bool changed = true; changed;) {
    changed = false;
    for (int f = 0; f < nf; ++f) {
      if (red[static_cast<size_t>(f)]) continue;
      int n = 0;
      for (int k = 0; k < 3; ++k) n += split.count(edgeKey(m.F(f, k), m.F(f, (k + 1) % 3))) > 0;
      if (n >= 2) markRed(f), changed = true;
    }
  }
  std::map<uint64_t, int> mid;
  int next = nv;
  for (uint64_t e : split) mid[e] = next++;
  MatX3 V(next, 3);
  V.topRows(nv) = m.V;
  for (const auto& [e, i] : mid) {
    const int a = static_cast<int>(e >> 32), b = static_cast<int>(e & 0xffffffffu);
    V.row(i) = 0.5 * (m.V.row(a) + m.V.row(b));
  }
  std::vector<std::array<int, 3>> F;
  F.reserve(static_cast<size_t>(nf + 3 * split.size()));
  auto midOf = [&](int a, int b) {
    auto it = mid.find(edgeKey(a, b));
    return it == mid.end() ? -1 : it->second;
  };
  for (int f = 0; f < nf; ++f) {
    const int a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
    const int ab = midOf(a, b), bc = midOf(b, c), ca = midOf(c, a);
    if (red[static_cast<size_t>(f)]) {
      F.push_back({a, ab, ca});
      F.push_back({ab, b, bc});
      F.push_back({ca, bc, c});
      F.push_back({ab, bc, ca});
    } else if (ab >= 0) {
      F.push_back({a, ab, c});
      F.push_back({ab, b, c});
    } else if (bc >= 0) {
      F.push_back({a, b, bc});
      F.push_back({a, bc, c});
    } else if (ca >= 0) {
      F.push_back({a, b, ca});
      F.push_back({ca, b, c});
    } else {
      F.push_back({a, b, c});
    }
  }
  m.V = std::move(V);
  m.F.resize(static_cast<int>(F.size()), 3);
  for (size_t f = 0; f < F.size(); ++f) m.F.row(static_cast<int>(f)) << F[f][0], F[f][1], F[f][2];
  return m.numFaces();
}

std::vector<std::string> FlatSoleReport::lines() const {
  std::vector<std::string> out;
  for (const FlatSoleFoot& f : feet) {
    if (f.cut_depth_m <= 0 && f.refinements == 0) continue;
    std::string s = "foot '" + f.foot + "': ";
    if (f.cut_depth_m > 0)
      s += "sole cut flat " + fmt("%.1f", 1e3 * f.cut_depth_m) + " mm above its lowest point (" +
           std::to_string(f.pressed_vertices) + " skin vertices pressed onto the ground)";
    if (f.refinements > 0)
      s += std::string(f.cut_depth_m > 0 ? ", " : "") + "sole refined " +
           std::to_string(f.refinements) + " times for its 5 patches";
    s += "; sole " + fmt("%.1f", 1e4 * f.sole_area_m2) + " cm^2, " +
         std::to_string(f.sole_vertices) + " vertices";
    out.push_back(s);
  }
  return out;
}

FlatSoleReport makeFlatSoles(TriMesh& m, const RobotSpec& robot, const FlatSoleOptions& o) {
  if (!(o.min_sole_radius_m > 0) || !(o.depth_step_m > 0) || !(o.max_depth_m >= o.depth_step_m) ||
      o.min_patch_vertices < 1 || o.max_refinements < 0)
    throwBadInput(
        "makeFlatSoles: min_sole_radius_m > 0, 0 < depth_step_m <= max_depth_m, "
        "min_patch_vertices >= 1 and max_refinements >= 0 are required");
  FlatSoleReport rep;
  const std::vector<int> feet = footLinks(robot);
  const double h = o.patches.sole_height_m;
  const int nv0 = m.numVertices();
  rep.feet.resize(feet.size());
  std::vector<int> owner = footOfVertex(m, robot, feet, o.patches.max_foot_distance_m);
  auto soleOf = [&](size_t k) {
    std::vector<int> s;
    for (int v = 0; v < m.numVertices(); ++v)
      if (owner[static_cast<size_t>(v)] == static_cast<int>(k) && m.V(v, 2) < h) s.push_back(v);
    return s;
  };
  auto enoughPatches = [&](const std::vector<int>& s) {
    const auto n = patchCounts(m, s, o.patches.centre_radius_fraction);
    return std::all_of(n.begin(), n.end(), [&](int c) { return c >= o.min_patch_vertices; });
  };
  std::vector<char> reaches(feet.size(), 0);
  // 1. The cut: a plane at the lowest point + depth, the vertices under it pressed to z = 0.
  for (size_t k = 0; k < feet.size(); ++k) {
    FlatSoleFoot& f = rep.feet[k];
    f.foot = robot.links[static_cast<size_t>(feet[k])].name;
    std::vector<int> region;
    for (int v = 0; v < m.numVertices(); ++v)
      if (owner[static_cast<size_t>(v)] == static_cast<int>(k)) region.push_back(v);
    if (region.empty()) continue;
    f.lowest_z_m = m.V(region[0], 2);
    for (int v : region) f.lowest_z_m = std::min(f.lowest_z_m, m.V(v, 2));
    // Remeshing and smoothing lift a round foot's bottom by a few mm: a foot whose lowest
    // point is within max_depth_m of the ground is cut; one higher does not reach it.
    if (f.lowest_z_m >= o.max_depth_m) continue;
    reaches[k] = 1;
    const std::vector<int> sole = soleOf(k);
    if (f.lowest_z_m < h && rmsRadius(m, sole) >= o.min_sole_radius_m && enoughPatches(sole))
      continue;
    // Deeper until the faces wholly under the plane cover a disc of min_sole_radius_m
    // (projected on the ground): a few scattered low vertices are no sole.
    std::vector<int> under;
    std::vector<char> is_under(static_cast<size_t>(m.numVertices()), 0);
    const double want = 3.14159265358979 * o.min_sole_radius_m * o.min_sole_radius_m;
    for (double d = o.depth_step_m;; d += o.depth_step_m) {
      d = std::min(d, o.max_depth_m);
      under.clear();
      std::fill(is_under.begin(), is_under.end(), 0);
      for (int v : region)
        if (m.V(v, 2) < f.lowest_z_m + d) under.push_back(v), is_under[static_cast<size_t>(v)] = 1;
      double area = 0;
      for (int t = 0; t < m.numFaces(); ++t) {
        const int a = m.F(t, 0), b = m.F(t, 1), c = m.F(t, 2);
        if (!is_under[static_cast<size_t>(a)] || !is_under[static_cast<size_t>(b)] ||
            !is_under[static_cast<size_t>(c)])
          continue;
        area += 0.5 * std::abs((m.V(b, 0) - m.V(a, 0)) * (m.V(c, 1) - m.V(a, 1)) -
                               (m.V(c, 0) - m.V(a, 0)) * (m.V(b, 1) - m.V(a, 1)));
      }
      f.cut_depth_m = d;
      if (area >= want || d >= o.max_depth_m) break;
    }
    for (int v : under)
      if (m.V(v, 2) > 0) m.V(v, 2) = 0, ++f.pressed_vertices;
    if (f.pressed_vertices == 0) f.cut_depth_m = 0;  // wide enough already: only refined
  }
  // 2. Refinement of the flat soles that are still short of vertices for their patches.
  for (int round = 0; round < o.max_refinements; ++round) {
    std::vector<int> red;
    std::vector<char> flat(static_cast<size_t>(m.numVertices()), 0);
    for (int v = 0; v < m.numVertices(); ++v) flat[static_cast<size_t>(v)] = m.V(v, 2) < h;
    for (size_t k = 0; k < feet.size(); ++k) {
      if (!reaches[k] || enoughPatches(soleOf(k))) continue;
      const size_t before = red.size();
      for (int f = 0; f < m.numFaces(); ++f) {
        const int a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
        if (flat[static_cast<size_t>(a)] && flat[static_cast<size_t>(b)] &&
            flat[static_cast<size_t>(c)] && owner[static_cast<size_t>(a)] == static_cast<int>(k))
          red.push_back(f);
      }
      if (red.size() > before) ++rep.feet[k].refinements;
    }
    if (red.empty()) break;
    refineFaces(m, red);
    owner = footOfVertex(m, robot, feet, o.patches.max_foot_distance_m);
  }
  // 3. What the soles are now.
  for (size_t k = 0; k < feet.size(); ++k) {
    const std::vector<int> sole = soleOf(k);
    rep.feet[k].sole_vertices = static_cast<int>(sole.size());
    std::vector<char> in(static_cast<size_t>(m.numVertices()), 0);
    for (int v : sole) in[static_cast<size_t>(v)] = 1;
    for (int f = 0; f < m.numFaces(); ++f) {
      const int a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
      if (!in[static_cast<size_t>(a)] || !in[static_cast<size_t>(b)] || !in[static_cast<size_t>(c)])
        continue;
      const Vec3 p = m.V.row(a), q = m.V.row(b), r = m.V.row(c);
      rep.feet[k].sole_area_m2 += 0.5 * (q - p).cross(r - p).norm();
    }
  }
  rep.added_vertices = m.numVertices() - nv0;
  return rep;
}

}  // namespace skinbot::design
