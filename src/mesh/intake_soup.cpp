// The intake's soup stages (mesh/intake_soup.h): plain C++ on the soup, no CGAL.
#include "mesh/intake_soup.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <unordered_map>

#include "mesh/union_find.h"

namespace skinbot::mesh::intake {

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", std::abs(x) < 1e-300 ? 0.0 : x);
  return buf;
}
std::string fmt(const Vec3& p) {
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "(" + std::string at -O3.
  std::string s = "(";
  s += fmt(p.x());
  s += ", ";
  s += fmt(p.y());
  s += ", ";
  s += fmt(p.z());
  s += ")";
  return s;
}

uint64_t edgeKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<uint64_t>(a) << 32) | static_cast<uint32_t>(b);
}

void SoupStages::checkInput(const TriMesh& m) {
  if (m.numFaces() < opt_.min_faces)
    fail("mesh has " + std::to_string(m.numFaces()) + " faces; a closed body needs at least " +
         std::to_string(opt_.min_faces));
  for (int v = 0; v < m.numVertices(); ++v)
    if (!m.V.row(v).allFinite())
      fail("vertex " + std::to_string(v) + " has a non-finite coordinate");
  for (int f = 0; f < m.numFaces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (m.F(f, k) < 0 || m.F(f, k) >= m.numVertices())
        fail("face " + std::to_string(f) + " refers to vertex " + std::to_string(m.F(f, k)) +
             " but the mesh has " + std::to_string(m.numVertices()) + " vertices");
}

void SoupStages::checkThickness(const std::vector<Vec3>& P) {
  Vec3 lo = Vec3::Constant(INFINITY), hi = -lo;
  for (const Vec3& p : P) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Vec3 ext = hi - lo;
  diag_ = ext.norm();
  const char* axis = "xyz";
  const std::string dims = fmt(ext.x()) + " x " + fmt(ext.y()) + " x " + fmt(ext.z());
  if (diag_ == 0) fail("all referenced vertices are at one point " + fmt(lo));
  for (int a = 0; a < 3; ++a)
    if (ext[a] <= opt_.min_thickness_rel * ext.maxCoeff())
      fail(std::string("mesh has ") + (ext[a] == 0 ? "zero" : "almost no") + " thickness along " +
           axis[a] + ": extent " + fmt(ext[a]) + " of " + dims);
  // Principal directions: a sheet that is thin along a tilted direction.
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : P) mean += p;
  mean /= static_cast<double>(P.size());
  Mat3 C = Mat3::Zero();
  for (const Vec3& p : P) C += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Mat3> es(C);
  Vec3 pext;
  for (int a = 0; a < 3; ++a) {
    double mn = INFINITY, mx = -INFINITY;
    for (const Vec3& p : P) {
      const double t = es.eigenvectors().col(a).dot(p - mean);
      mn = std::min(mn, t), mx = std::max(mx, t);
    }
    pext[a] = mx - mn;
  }
  if (pext[0] <= opt_.min_thickness_rel * pext.maxCoeff())
    fail("mesh is flat: thickness " + fmt(pext[0]) + " along direction " +
         fmt(Vec3(es.eigenvectors().col(0))) + " against extents " + fmt(pext[2]) + " x " +
         fmt(pext[1]) + " (bbox " + dims + ")");
}

void SoupStages::normalize() {
  std::vector<char> used(s_.V.size(), 0);
  for (const Tri& t : s_.F)
    for (int v : t) used[v] = 1;
  Vec3 lo = Vec3::Constant(INFINITY), hi = -lo;
  for (size_t v = 0; v < s_.V.size(); ++v)
    if (used[v]) lo = lo.cwiseMin(s_.V[v]), hi = hi.cwiseMax(s_.V[v]);
  centre_ = 0.5 * (lo + hi);
  scale_ = (hi - lo).norm();
  // Snapped so that the same body in another unit gives the same numbers: the repairs that
  // build new geometry (CGAL's self-intersection removal) are not stable under rounding.
  auto snap = [](double x) { return std::ldexp(std::round(std::ldexp(x, 36)), -36); };
  original_.clear();
  for (Vec3& p : s_.V) {
    const Vec3 q = (p - centre_) / scale_;
    const Vec3 sn(snap(q.x()), snap(q.y()), snap(q.z()));
    // Each snapped position remembers its input point (the lexicographically least one when
    // several snap together), so that vertices the repairs keep come back exactly.
    auto [it, inserted] = original_.emplace(std::array<double, 3>{sn.x(), sn.y(), sn.z()}, p);
    if (!inserted && std::lexicographical_compare(p.data(), p.data() + 3, it->second.data(),
                                                  it->second.data() + 3))
      it->second = p;
    p = sn;
  }
  lo = Vec3::Constant(INFINITY), hi = -lo;
  for (size_t v = 0; v < s_.V.size(); ++v)
    if (used[v]) lo = lo.cwiseMin(s_.V[v]), hi = hi.cwiseMax(s_.V[v]);
  diag_ = (hi - lo).norm();
}

void SoupStages::canonicalize() {
  const int n = static_cast<int>(s_.V.size());
  std::vector<int> order(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const Vec3 &p = s_.V[a], &q = s_.V[b];
    if (p.x() != q.x()) return p.x() < q.x();
    if (p.y() != q.y()) return p.y() < q.y();
    return p.z() < q.z();
  });
  std::vector<int> id(static_cast<size_t>(n));
  std::vector<Vec3> V(static_cast<size_t>(n));
  std::vector<int> input(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    id[order[k]] = k;
    V[k] = s_.V[order[k]];
    input[k] = inputIndex(order[k]);
  }
  s_.V.swap(V);
  input_index_.swap(input);
  for (Tri& t : s_.F) {
    for (int& v : t) v = id[v];
    const int r = static_cast<int>(std::min_element(t.begin(), t.end()) - t.begin());
    std::rotate(t.begin(), t.begin() + r, t.end());  // same cyclic order: same orientation
  }
  std::sort(s_.F.begin(), s_.F.end());
}

void SoupStages::mergeVertices() {
  const double tol = opt_.merge_tolerance_rel * diag_;
  const int n = static_cast<int>(s_.V.size());
  std::vector<int> rep(static_cast<size_t>(n));
  int merged = 0;
  if (tol > 0) {
    // Greedy in index order: a vertex joins the lowest-index representative within tol.
    struct Hash {
      size_t operator()(const std::array<int64_t, 3>& k) const {
        return static_cast<size_t>(k[0] * 73856093LL ^ k[1] * 19349663LL ^ k[2] * 83492791LL);
      }
    };
    std::unordered_map<std::array<int64_t, 3>, std::vector<int>, Hash> grid;
    auto cell = [&](const Vec3& p) {
      return std::array<int64_t, 3>{static_cast<int64_t>(std::floor(p.x() / tol)),
                                    static_cast<int64_t>(std::floor(p.y() / tol)),
                                    static_cast<int64_t>(std::floor(p.z() / tol))};
    };
    for (int i = 0; i < n; ++i) {
      const auto c = cell(s_.V[i]);
      int best = -1;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
            if (it == grid.end()) continue;
            for (int j : it->second)
              if ((s_.V[j] - s_.V[i]).norm() <= tol && (best < 0 || j < best)) best = j;
          }
      if (best >= 0) {
        rep[i] = best;
        ++merged;
      } else {
        rep[i] = i;
        grid[c].push_back(i);
      }
    }
  } else {
    std::map<std::array<double, 3>, int> exact;
    for (int i = 0; i < n; ++i) {
      auto [it, inserted] =
          exact.emplace(std::array<double, 3>{s_.V[i].x(), s_.V[i].y(), s_.V[i].z()}, i);
      rep[i] = it->second;
      merged += !inserted;
    }
  }
  // Only vertices that faces use count as merged.
  std::vector<char> used(static_cast<size_t>(n), 0);
  for (const Tri& t : s_.F)
    for (int v : t) used[v] = 1;
  int merged_used = 0;
  for (int i = 0; i < n; ++i) merged_used += (used[i] && rep[i] != i);
  (void)merged;
  for (Tri& t : s_.F)
    for (int& v : t) v = rep[v];
  note(repair_names::kMergedVertices, merged_used);
}

void SoupStages::dropBadFaces() {
  std::vector<Tri> kept;
  kept.reserve(s_.F.size());
  std::map<Tri, int> seen;
  int degenerate = 0, duplicate = 0;
  for (const Tri& t : s_.F) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      ++degenerate;
      continue;
    }
    Tri key = t;
    std::sort(key.begin(), key.end());
    if (!seen.emplace(key, 1).second) {
      ++duplicate;
      continue;
    }
    kept.push_back(t);
  }
  s_.F.swap(kept);
  note(repair_names::kDegenerateFaces, degenerate);
  note(repair_names::kDuplicateFaces, duplicate);
  if (static_cast<int>(s_.F.size()) < opt_.min_faces)
    fail("only " + std::to_string(s_.F.size()) +
         " faces are left after removing degenerate and duplicated faces");
}

void SoupStages::checkEdges() {
  std::unordered_map<uint64_t, int> count;
  count.reserve(s_.F.size() * 2);
  for (const Tri& t : s_.F)
    for (int k = 0; k < 3; ++k) ++count[edgeKey(t[k], t[(k + 1) % 3])];
  int bad = 0;
  uint64_t first = 0;
  int first_count = 0;
  for (const auto& [key, c] : count)
    if (c > 2) {
      if (bad == 0 || key < first) first = key, first_count = c;
      ++bad;
    }
  if (bad == 0) return;
  const int i = static_cast<int>(first >> 32), j = static_cast<int>(first & 0xffffffffu);
  fail("non-manifold edge between vertices " + std::to_string(inputIndex(i)) + " and " +
       std::to_string(inputIndex(j)) + " at " + fmt(toInput(0.5 * (s_.V[i] + s_.V[j]))) +
       " shared by " + std::to_string(first_count) + " faces" +
       (bad > 1 ? " (" + std::to_string(bad) + " such edges in all)" : std::string()) +
       "; an edge must be shared by exactly two faces (is this two bodies touching along an "
       "edge?)");
}

void SoupStages::splitVertices() {
  const int nv = static_cast<int>(s_.V.size());
  std::vector<std::vector<int>> vf(static_cast<size_t>(nv));
  for (int f = 0; f < static_cast<int>(s_.F.size()); ++f)
    for (int v : s_.F[f]) vf[v].push_back(f);
  int split = 0;
  for (int v = 0; v < nv; ++v) {
    const auto& fs = vf[v];
    if (fs.size() < 2) continue;
    UnionFind uf(static_cast<int>(fs.size()));
    std::map<int, int> other;  // neighbour vertex -> local face
    for (size_t i = 0; i < fs.size(); ++i)
      for (int w : s_.F[fs[i]]) {
        if (w == v) continue;
        auto [it, inserted] = other.emplace(w, static_cast<int>(i));
        if (!inserted) uf.unite(static_cast<int>(i), it->second);
      }
    std::map<int, std::vector<int>> fans;  // root (lowest local face) -> faces
    for (size_t i = 0; i < fs.size(); ++i) fans[uf.find(static_cast<int>(i))].push_back(fs[i]);
    if (fans.size() < 2) continue;
    ++split;
    const Vec3 p = s_.V[v];
    bool first = true;
    for (const auto& [root, faces] : fans) {
      int copy = v;
      if (!first) {
        copy = static_cast<int>(s_.V.size());
        s_.V.push_back(p);
        for (int f : faces)
          for (int& w : s_.F[f])
            if (w == v) w = copy;
      }
      first = false;
      // Pull the copy 1% of the way to its fan's ring centroid so the fans stop touching.
      Vec3 c = Vec3::Zero();
      int n = 0;
      for (int f : faces)
        for (int w : s_.F[f])
          if (w != copy) c += s_.V[w], ++n;
      s_.V[copy] = p + 0.01 * (c / n - p);
    }
  }
  note(repair_names::kSplitVertices, split);
}

void SoupStages::compact() {
  // Keeps the relative order of the vertices that faces use.
  std::vector<int> id(s_.V.size(), -1);
  for (const Tri& t : s_.F)
    for (int v : t) id[v] = 0;
  std::vector<Vec3> V;
  for (size_t v = 0; v < id.size(); ++v)
    if (id[v] == 0) id[v] = static_cast<int>(V.size()), V.push_back(s_.V[v]);
  for (Tri& t : s_.F)
    for (int& v : t) v = id[v];
  s_.V.swap(V);
}

void SoupStages::pickComponent() {
  const int nf = static_cast<int>(s_.F.size());
  UnionFind uf(nf);
  std::unordered_map<uint64_t, int> first;
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      auto [it, ins] = first.emplace(edgeKey(s_.F[f][k], s_.F[f][(k + 1) % 3]), f);
      if (!ins) uf.unite(f, it->second);
    }
  struct Comp {
    int faces = 0;
    double area = 0;
    Vec3 lo = Vec3::Constant(INFINITY), hi = -Vec3::Constant(INFINITY);
  };
  std::map<int, Comp> comps;  // by lowest face index: deterministic order
  double total = 0;
  for (int f = 0; f < nf; ++f) {
    Comp& c = comps[uf.find(f)];
    const Vec3 &a = s_.V[s_.F[f][0]], &b = s_.V[s_.F[f][1]], &d = s_.V[s_.F[f][2]];
    const double A = 0.5 * (b - a).cross(d - a).norm();
    ++c.faces, c.area += A, total += A;
    for (const Vec3* p : {&a, &b, &d}) c.lo = c.lo.cwiseMin(*p), c.hi = c.hi.cwiseMax(*p);
  }
  if (comps.size() == 1) return;
  int best = comps.begin()->first;
  for (const auto& [root, c] : comps)
    if (c.area > comps[best].area) best = root;
  std::string list;
  int big = 0, k = 0;
  for (const auto& [root, c] : comps) {
    if (root != best && c.area > opt_.tiny_component_area_rel * total) ++big;
    if (k++ < 6)
      list += "; " + std::to_string(c.faces) + " faces, area " +
              fmt(inputLength(inputLength(c.area))) + ", bbox " + fmt(toInput(c.lo)) + " to " +
              fmt(toInput(c.hi));
  }
  if (big > 0)
    fail("mesh has " + std::to_string(comps.size()) + " separate components of which " +
         std::to_string(big + 1) + " are not tiny (more than " +
         fmt(100 * opt_.tiny_component_area_rel) + "% of the area)" + list +
         (comps.size() > 6 ? "; ..." : "") + "; join them into one body or pass one at a time");
  std::vector<Tri> kept;
  int dropped_faces = 0;
  for (int f = 0; f < nf; ++f)
    if (uf.find(f) == best)
      kept.push_back(s_.F[f]);
    else
      ++dropped_faces;
  s_.F.swap(kept);
  note(repair_names::kDroppedComponents, static_cast<int>(comps.size()) - 1);
  note(repair_names::kDroppedComponentFaces, dropped_faces);
}

}  // namespace skinbot::mesh::intake
