// Mesh intake. All of skinbot's CGAL repair code lives in this translation unit.
//
// Stages (each a function below, called in order by intakeMesh):
//   1. checkInput            sizes, indices, finite coordinates
//   2. checkThickness        zero or tiny extent along an axis or a principal direction
//   3. mergeVertices         near-duplicate vertices (grid hash, tolerance relative to D)
//   4. dropBadFaces          faces with a repeated vertex, duplicated faces
//   5. checkEdges            edges shared by 3+ faces are an error (never guessed)
//   6. splitVertices         non-manifold (bowtie) vertices: one copy per fan, copies
//                            pulled a little into their own fan so they no longer touch
//   7. orientSoup            CGAL orient_polygon_soup, then outward by signed volume
//   8. (CGAL Surface_mesh)   degenerate faces, stitching, self-intersections (local ones
//                            on a closed mesh: autorefine and keep the outer surface)
//   9. pickComponent         keep the largest component if the others are tiny
//  10. fillHoles             small holes: triangulate_refine_and_fair_hole; else error
//  11. final orientation, volume check, checkMesh
#ifndef CGAL_EIGEN3_ENABLED
#define CGAL_EIGEN3_ENABLED 1
#endif
#include "mesh/mesh_repair.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/repair_self_intersections.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/stitch_borders.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <unordered_map>

#include "core/error.h"

namespace skinbot::mesh {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using Tri = std::array<int, 3>;

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", std::abs(x) < 1e-300 ? 0.0 : x);
  return buf;
}
std::string fmt(const Vec3& p) {
  return "(" + fmt(p.x()) + ", " + fmt(p.y()) + ", " + fmt(p.z()) + ")";
}

uint64_t edgeKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<uint64_t>(a) << 32) | static_cast<uint32_t>(b);
}

struct UnionFind {
  std::vector<int> p;
  explicit UnionFind(int n) : p(static_cast<size_t>(n)) { std::iota(p.begin(), p.end(), 0); }
  int find(int x) {
    while (p[x] != x) x = p[x] = p[p[x]];
    return x;
  }
  void unite(int a, int b) {
    a = find(a), b = find(b);
    if (a != b) p[std::max(a, b)] = std::min(a, b);  // smallest index is the root
  }
};

/// The mesh while it is a soup: positions and triangles in input vertex numbering.
struct Soup {
  std::vector<Vec3> V;
  std::vector<Tri> F;
};

class Intake {
 public:
  Intake(const IntakeOptions& o, const std::string& source) : opt_(o), src_(source) {}

  [[noreturn]] void fail(const std::string& what) const { throwBadInput(src_ + ": " + what); }
  void note(const char* what, int count) {
    if (count > 0) report_.repairs.push_back({what, count});
  }

  IntakeReport run(TriMesh& mesh);

 private:
  void checkInput(const TriMesh& m);
  void checkThickness(const std::vector<Vec3>& P);
  void mergeVertices();
  void dropBadFaces();
  void checkEdges();
  void splitVertices();
  void orientSoup();
  void compact();
  /// Throws on self-intersections unless they are local and may_repair (then the
  /// outer surface of the union replaces sm).
  void checkSelfIntersections(SurfaceMesh& sm, bool may_repair);
  void pickComponent();
  void fillHoles(SurfaceMesh& sm);

  const IntakeOptions& opt_;
  std::string src_;
  IntakeReport report_;
  Soup s_;
  double diag_ = 0;
  std::string repair_failures_;  ///< why automatic self-intersection repair was refused
};

void Intake::checkInput(const TriMesh& m) {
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

void Intake::checkThickness(const std::vector<Vec3>& P) {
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

void Intake::mergeVertices() {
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

void Intake::dropBadFaces() {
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

void Intake::checkEdges() {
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
  fail("non-manifold edge between vertices " + std::to_string(i) + " and " + std::to_string(j) +
       " at " + fmt(0.5 * (s_.V[i] + s_.V[j])) + " shared by " + std::to_string(first_count) +
       " faces" + (bad > 1 ? " (" + std::to_string(bad) + " such edges in all)" : std::string()) +
       "; an edge must be shared by exactly two faces (is this two bodies touching along an "
       "edge?)");
}

void Intake::splitVertices() {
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

void Intake::orientSoup() {
  std::vector<Point> pts;
  pts.reserve(s_.V.size());
  for (const Vec3& p : s_.V) pts.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::vector<std::size_t>> polys;
  polys.reserve(s_.F.size());
  for (const Tri& t : s_.F)
    polys.push_back(
        {static_cast<size_t>(t[0]), static_cast<size_t>(t[1]), static_cast<size_t>(t[2])});
  const size_t npts = pts.size();
  PMP::orient_polygon_soup(pts, polys);
  if (pts.size() != npts || polys.size() != s_.F.size())
    fail("the surface cannot be oriented consistently (it is one-sided, like a Moebius strip)");
  // Outward: signed volume of the soup (holes are small at worst, so the sign is reliable).
  double vol = 0;
  for (const auto& q : polys) vol += s_.V[q[0]].dot(s_.V[q[1]].cross(s_.V[q[2]]));
  int flipped = 0;
  for (size_t f = 0; f < polys.size(); ++f) {
    Tri t{static_cast<int>(polys[f][0]), static_cast<int>(polys[f][1]),
          static_cast<int>(polys[f][2])};
    if (vol < 0) std::swap(t[1], t[2]);
    // Same cyclic order as the input face?
    const Tri& in = s_.F[f];
    const int r = static_cast<int>(std::find(t.begin(), t.end(), in[0]) - t.begin());
    if (r == 3)
      throwInternal("orient_polygon_soup changed the vertices of face " + std::to_string(f));
    if (t[(r + 1) % 3] != in[1]) ++flipped;
    s_.F[f] = t;
  }
  note(repair_names::kFlippedFaces, flipped);
}

void Intake::compact() {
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

void Intake::pickComponent() {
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
      list += "; " + std::to_string(c.faces) + " faces, area " + fmt(c.area) + ", bbox " +
              fmt(c.lo) + " to " + fmt(c.hi);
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

Vec3 toVec(const Point& p) { return Vec3(p.x(), p.y(), p.z()); }

void Intake::checkSelfIntersections(SurfaceMesh& sm, bool may_repair) {
  using Face = SurfaceMesh::Face_index;
  std::vector<std::pair<Face, Face>> pairs;
  PMP::self_intersections(faces(sm), sm, std::back_inserter(pairs));
  if (pairs.empty()) return;
  std::vector<char> involved(sm.number_of_faces(), 0);
  int n_involved = 0;
  for (const auto& [f, g] : pairs)
    for (Face h : {f, g}) n_involved += !involved[h], involved[h] = 1;
  const bool local = n_involved <= opt_.max_self_intersection_faces_rel * sm.number_of_faces();
  if (may_repair && opt_.repair_self_intersections && local && CGAL::is_closed(sm)) {
    // A local overlap (a tail dipping into the rump). Try CGAL's local remeshing first,
    // then the outer surface of the union; accept a result only if it is closed, free of
    // intersections and keeps the volume within 5% and at least half the faces.
    const double volume = std::abs(PMP::volume(sm));
    auto acceptable = [&](SurfaceMesh& m, const char* method) {
      m.collect_garbage();
      const double v = m.is_empty() ? 0.0 : std::abs(PMP::volume(m));
      std::string why;
      if (m.is_empty() || !CGAL::is_closed(m))
        why = "left the surface open";
      else if (PMP::does_self_intersect(m))
        why = "left intersections";
      else if (2 * m.number_of_faces() < sm.number_of_faces())
        why = "removed " + std::to_string(sm.number_of_faces() - m.number_of_faces()) + " of " +
              std::to_string(sm.number_of_faces()) + " faces";
      else if (std::abs(v - volume) > 0.05 * volume)
        why = "changed the volume from " + fmt(volume) + " to " + fmt(v);
      if (!why.empty()) repair_failures_ += std::string("; ") + method + " " + why;
      return why.empty();
    };
    SurfaceMesh copy = sm;
    bool ok = PMP::experimental::remove_self_intersections(
        copy, CGAL::parameters::preserve_genus(false).number_of_iterations(15));
    if (!ok) repair_failures_ += "; local remeshing (remove_self_intersections) gave up";
    ok = ok && acceptable(copy, "local remeshing");
    if (!ok) {
      copy = sm;
      ok = PMP::experimental::autorefine_and_remove_self_intersections(copy);
      if (!ok) repair_failures_ += "; autorefinement gave up";
      ok = ok && acceptable(copy, "autorefinement");
    }
    if (ok) {
      {
        sm = std::move(copy);
        note(repair_names::kSelfIntersections, static_cast<int>(pairs.size()));
        return;
      }
    }
  }
  auto key = [](const std::pair<Face, Face>& p) {
    const size_t a = p.first, b = p.second;
    return std::pair<size_t, size_t>(std::min(a, b), std::max(a, b));
  };
  const auto first = *std::min_element(pairs.begin(), pairs.end(),
                                       [&](auto& a, auto& b) { return key(a) < key(b); });
  auto centroid = [&](Face f) {
    Vec3 c = Vec3::Zero();
    for (auto v : vertices_around_face(sm.halfedge(f), sm)) c += toVec(sm.point(v));
    return Vec3(c / 3.0);
  };
  Vec3 lo = Vec3::Constant(INFINITY), hi = -lo;
  for (const auto& [f, g] : pairs)
    for (Face h : {f, g}) lo = lo.cwiseMin(centroid(h)), hi = hi.cwiseMax(centroid(h));
  fail(std::to_string(pairs.size()) +
       " pairs of faces intersect each other (the surface passes through itself); for example "
       "the faces with centroids " +
       fmt(centroid(first.first)) + " and " + fmt(centroid(first.second)) +
       "; all of them lie within " + fmt(lo) + " to " + fmt(hi) +
       "; overlapping parts must be united into one surface (a mesh boolean) before intake");
}

void Intake::fillHoles(SurfaceMesh& sm) {
  using Halfedge = SurfaceMesh::Halfedge_index;
  std::vector<char> seen(sm.number_of_halfedges(), 0);
  struct Hole {
    Halfedge h;
    int edges = 0;
    double perimeter = 0;
    Vec3 centre = Vec3::Zero();
  };
  std::vector<Hole> holes;
  int border_edges = 0;
  for (Halfedge h : sm.halfedges()) {
    if (!sm.is_border(h) || seen[h]) continue;
    Hole hole{h};
    Halfedge g = h;
    do {
      seen[g] = 1;
      ++hole.edges;
      const Vec3 a = toVec(sm.point(sm.source(g))), b = toVec(sm.point(sm.target(g)));
      hole.perimeter += (b - a).norm();
      hole.centre += a;
      g = sm.next(g);
    } while (g != h);
    hole.centre /= hole.edges;
    border_edges += hole.edges;
    holes.push_back(hole);
  }
  if (holes.empty()) return;
  const Hole& largest = *std::max_element(
      holes.begin(), holes.end(), [](const Hole& a, const Hole& b) { return a.edges < b.edges; });
  for (const Hole& hole : holes)
    if (hole.edges > opt_.max_hole_edges || hole.perimeter > opt_.max_hole_perimeter_rel * diag_)
      fail("open boundary of " + std::to_string(border_edges) + " edges in " +
           std::to_string(holes.size()) + " holes; the largest has " +
           std::to_string(largest.edges) + " edges (perimeter " + fmt(largest.perimeter) +
           ") around " + fmt(largest.centre) + "; holes are filled only up to " +
           std::to_string(opt_.max_hole_edges) + " edges and perimeter " +
           fmt(opt_.max_hole_perimeter_rel * diag_) + " (" + fmt(opt_.max_hole_perimeter_rel) +
           " of the bbox diagonal): close the mesh or raise the limits");
  int added = 0;
  for (const Hole& hole : holes) {
    std::vector<SurfaceMesh::Face_index> new_faces;
    std::vector<SurfaceMesh::Vertex_index> new_vertices;
    PMP::triangulate_refine_and_fair_hole(sm, hole.h, std::back_inserter(new_faces),
                                          std::back_inserter(new_vertices));
    if (new_faces.empty())
      fail("could not fill the hole of " + std::to_string(hole.edges) + " edges around " +
           fmt(hole.centre));
    added += static_cast<int>(new_faces.size());
  }
  note(repair_names::kFilledHoles, static_cast<int>(holes.size()));
  note(repair_names::kHoleFaces, added);
}

IntakeReport Intake::run(TriMesh& mesh) {
  const auto t0 = std::chrono::steady_clock::now();
  report_.source = src_;
  report_.input_vertices = mesh.numVertices();
  report_.input_faces = mesh.numFaces();
  checkInput(mesh);
  s_.V.resize(static_cast<size_t>(mesh.numVertices()));
  for (int v = 0; v < mesh.numVertices(); ++v) s_.V[v] = mesh.V.row(v).transpose();
  s_.F.resize(static_cast<size_t>(mesh.numFaces()));
  for (int f = 0; f < mesh.numFaces(); ++f) s_.F[f] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
  {
    std::vector<char> used(s_.V.size(), 0);
    for (const Tri& t : s_.F)
      for (int v : t) used[v] = 1;
    std::vector<Vec3> P;
    for (size_t v = 0; v < s_.V.size(); ++v)
      if (used[v]) P.push_back(s_.V[v]);
    note(repair_names::kUnreferencedVertices, static_cast<int>(s_.V.size() - P.size()));
    checkThickness(P);
  }
  mergeVertices();
  dropBadFaces();
  checkEdges();
  splitVertices();
  orientSoup();
  compact();

  SurfaceMesh sm;
  {
    std::vector<Point> pts;
    for (const Vec3& p : s_.V) pts.emplace_back(p.x(), p.y(), p.z());
    std::vector<std::array<size_t, 3>> polys;
    for (const Tri& t : s_.F)
      polys.push_back(
          {static_cast<size_t>(t[0]), static_cast<size_t>(t[1]), static_cast<size_t>(t[2])});
    if (!PMP::is_polygon_soup_a_polygon_mesh(polys))
      throwInternal(src_ + ": the repaired soup is not a polygon mesh");
    PMP::polygon_soup_to_polygon_mesh(pts, polys, sm);
  }
  // Zero-area faces with distinct vertices (needles, caps): collapsed by CGAL.
  {
    const double amin = opt_.degenerate_area_rel * diag_ * diag_;
    int degenerate = 0;
    for (auto f : sm.faces()) {
      auto h = sm.halfedge(f);
      const Vec3 a = toVec(sm.point(sm.source(h))), b = toVec(sm.point(sm.target(h))),
                 c = toVec(sm.point(sm.target(sm.next(h))));
      degenerate += 0.5 * (b - a).cross(c - a).norm() <= amin;
    }
    if (degenerate > 0) {
      const int before = static_cast<int>(sm.number_of_faces());
      if (!PMP::remove_degenerate_faces(sm))
        fail(std::to_string(degenerate) + " zero-area faces could not be removed");
      sm.collect_garbage();
      note(repair_names::kDegenerateFaces, before - static_cast<int>(sm.number_of_faces()));
    }
  }
  note(repair_names::kStitchedEdges, static_cast<int>(PMP::stitch_borders(sm)));
  sm.collect_garbage();
  checkSelfIntersections(sm, true);

  // Back to a soup for the component choice (deterministic face order), then holes.
  auto toSoup = [&](const SurfaceMesh& m) {
    s_.V.clear(), s_.F.clear();
    std::vector<int> id(m.number_of_vertices(), -1);
    for (auto v : m.vertices())
      id[v] = static_cast<int>(s_.V.size()), s_.V.push_back(toVec(m.point(v)));
    for (auto f : m.faces()) {
      Tri t{};
      int k = 0;
      for (auto v : vertices_around_face(m.halfedge(f), m)) t[k++] = id[v];
      s_.F.push_back(t);
    }
  };
  toSoup(sm);
  pickComponent();
  compact();
  sm.clear();
  {
    std::vector<Point> pts;
    for (const Vec3& p : s_.V) pts.emplace_back(p.x(), p.y(), p.z());
    std::vector<std::array<size_t, 3>> polys;
    for (const Tri& t : s_.F)
      polys.push_back(
          {static_cast<size_t>(t[0]), static_cast<size_t>(t[1]), static_cast<size_t>(t[2])});
    PMP::polygon_soup_to_polygon_mesh(pts, polys, sm);
  }
  const int faces_before_fill = static_cast<int>(sm.number_of_faces());
  fillHoles(sm);
  if (static_cast<int>(sm.number_of_faces()) != faces_before_fill)
    checkSelfIntersections(sm, false);
  if (!CGAL::is_closed(sm)) throwInternal(src_ + ": the mesh is still open after hole filling");
  double volume = PMP::volume(sm);
  if (volume < 0) {
    PMP::reverse_face_orientations(sm);
    volume = -volume;
    note(repair_names::kReversedAll, static_cast<int>(sm.number_of_faces()));
  }
  toSoup(sm);
  Vec3 lo = Vec3::Constant(INFINITY), hi = -lo;
  for (const Vec3& p : s_.V) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double box = (hi - lo).prod();
  if (volume <= opt_.min_volume_rel * box)
    fail("mesh encloses almost no volume: " + fmt(volume) + " against a bounding box of " +
         fmt(box) + " (" + fmt(hi.x() - lo.x()) + " x " + fmt(hi.y() - lo.y()) + " x " +
         fmt(hi.z() - lo.z()) + "); is it a double-sided sheet?");

  mesh.V.resize(static_cast<int>(s_.V.size()), 3);
  for (size_t v = 0; v < s_.V.size(); ++v) mesh.V.row(static_cast<int>(v)) = s_.V[v].transpose();
  mesh.F.resize(static_cast<int>(s_.F.size()), 3);
  for (size_t f = 0; f < s_.F.size(); ++f)
    mesh.F.row(static_cast<int>(f)) << s_.F[f][0], s_.F[f][1], s_.F[f][2];
  report_.final_report = checkMesh(mesh, opt_.degenerate_area_rel * diag_ * diag_);
  if (!report_.final_report.watertight() || report_.final_report.components != 1) {
    std::string p;
    for (const auto& q : report_.final_report.problems()) p += "; " + q;
    throwInternal(src_ + ": mesh intake left problems" + p);
  }
  report_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report_;
}

}  // namespace

int IntakeReport::count(const std::string& what) const {
  int n = 0;
  for (const auto& r : repairs)
    if (r.what == what) n += r.count;
  return n;
}

std::vector<std::string> IntakeReport::lines() const {
  std::vector<std::string> out;
  for (const auto& r : repairs) out.push_back(r.str());
  if (out.empty()) out.emplace_back("no repair needed");
  return out;
}

IntakeReport intakeMesh(TriMesh& mesh, const IntakeOptions& options,
                        const std::string& source_name) {
  if (options.merge_tolerance_rel < 0 || options.merge_tolerance_rel > 1e-2)
    throwBadInput("IntakeOptions.merge_tolerance_rel must be in [0, 1e-2], got " +
                  fmt(options.merge_tolerance_rel));
  if (options.max_hole_edges < 0) throwBadInput("IntakeOptions.max_hole_edges must be >= 0");
  if (options.min_faces < 4) throwBadInput("IntakeOptions.min_faces must be >= 4");
  return Intake(options, source_name).run(mesh);
}

std::vector<std::array<int, 3>> triangulatePolyline(const std::vector<Vec3>& loop) {
  std::vector<std::array<int, 3>> out;
  if (loop.size() < 3) return out;
  std::vector<Kernel::Point_3> pts;
  pts.reserve(loop.size());
  for (const Vec3& p : loop) pts.emplace_back(p.x(), p.y(), p.z());
  std::vector<CGAL::Triple<int, int, int>> patch;
  PMP::triangulate_hole_polyline(pts, std::back_inserter(patch));
  Vec3 want = Vec3::Zero(), got = Vec3::Zero();
  for (size_t k = 0; k < loop.size(); ++k) want += loop[k].cross(loop[(k + 1) % loop.size()]);
  for (const auto& t : patch) {
    out.push_back({t.first, t.second, t.third});
    got += (loop[static_cast<size_t>(t.second)] - loop[static_cast<size_t>(t.first)])
               .cross(loop[static_cast<size_t>(t.third)] - loop[static_cast<size_t>(t.first)]);
  }
  if (got.dot(want) < 0)
    for (auto& t : out) std::swap(t[1], t[2]);
  return out;
}

}  // namespace skinbot::mesh
