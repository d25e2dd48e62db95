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
//   2b. normalize, canonicalize  centre and divide by D, snap to 2^-36 D, sort vertices and
//                            faces: units and element order do not reach the later stages
//                            (kept input vertices come back exactly at the end)
//   7. orientSoup            CGAL orient_polygon_soup, then outward by signed volume
//                            (then canonicalize again: flipped faces do not either)
//   8. (CGAL Surface_mesh)   degenerate faces, stitching, small holes filled
//                            (triangulate_refine_and_fair_hole; larger ones are an error),
//                            self-intersections (local ones on the closed mesh: remeshed or
//                            autorefined, the outer surface kept), degenerate faces again
//   9. pickComponent         keep the largest component if the others are tiny
//  10. fillHoles             holes left at this point: as in 8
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
#include <CGAL/boost/graph/Euler_operations.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <unordered_map>

#include "core/error.h"
#include "mesh/intake_soup.h"
#include "mesh/signed_volume.h"
#include "mesh/union_find.h"

namespace skinbot::mesh {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using intake::edgeKey;
using intake::fmt;
using intake::Tri;
/// The intake: the soup stages (mesh/intake_soup.h) and the CGAL stages below, run in order.
class Intake : public intake::SoupStages {
 public:
  using SoupStages::SoupStages;

  IntakeReport run(TriMesh& mesh);

 private:
  /// Copies mesh into the soup, counts unreferenced vertices, checkThickness.
  void loadSoup(const TriMesh& mesh);
  void orientSoup();
  /// The soup as a CGAL surface mesh (it must be a polygon mesh by now).
  [[nodiscard]] SurfaceMesh toSurfaceMesh() const;
  /// The soup := the faces of m (vertices renumbered in m's order).
  void toSoup(const SurfaceMesh& m);
  /// Faces of area <= degenerate_area_rel * D^2 with distinct vertices (needles, caps):
  /// removed by CGAL when exactly flat, else collapsed (needles) or flipped (caps).
  void removeDegenerateFaces(SurfaceMesh& sm);
  /// Reverses a closed inward mesh; returns its (positive) volume.
  double orientOutward(SurfaceMesh& sm);
  /// Volume check, the soup written to mesh, final checkMesh.
  void finish(double volume, TriMesh& mesh);
  /// Throws on self-intersections unless they are local and may_repair (then the
  /// outer surface of the union replaces sm).
  void checkSelfIntersections(SurfaceMesh& sm, bool may_repair);
  void fillHoles(SurfaceMesh& sm);

  std::string repair_failures_;  ///< why automatic self-intersection repair was refused
};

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
  for (const auto& q : polys)
    vol += tetSignedVolume(Vec3::Zero(), s_.V[q[0]], s_.V[q[1]], s_.V[q[2]]);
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
       fmt(toInput(centroid(first.first))) + " and " + fmt(toInput(centroid(first.second))) +
       "; all of them lie within " + fmt(toInput(lo)) + " to " + fmt(toInput(hi)) +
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
           std::to_string(largest.edges) + " edges (perimeter " +
           fmt(inputLength(largest.perimeter)) + ") around " + fmt(toInput(largest.centre)) +
           "; holes are filled only up to " + std::to_string(opt_.max_hole_edges) +
           " edges and perimeter " + fmt(inputLength(opt_.max_hole_perimeter_rel * diag_)) + " (" +
           fmt(opt_.max_hole_perimeter_rel) +
           " of the bbox diagonal): close the mesh or raise the limits");
  int added = 0;
  for (const Hole& hole : holes) {
    std::vector<SurfaceMesh::Face_index> new_faces;
    std::vector<SurfaceMesh::Vertex_index> new_vertices;
    PMP::triangulate_refine_and_fair_hole(sm, hole.h, std::back_inserter(new_faces),
                                          std::back_inserter(new_vertices));
    if (new_faces.empty())
      fail("could not fill the hole of " + std::to_string(hole.edges) + " edges around " +
           fmt(toInput(hole.centre)));
    added += static_cast<int>(new_faces.size());
  }
  note(repair_names::kFilledHoles, static_cast<int>(holes.size()));
  note(repair_names::kHoleFaces, added);
}

void Intake::loadSoup(const TriMesh& mesh) {
  s_.V.resize(static_cast<size_t>(mesh.numVertices()));
  for (int v = 0; v < mesh.numVertices(); ++v) s_.V[v] = mesh.V.row(v).transpose();
  s_.F.resize(static_cast<size_t>(mesh.numFaces()));
  for (int f = 0; f < mesh.numFaces(); ++f) s_.F[f] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
  std::vector<char> used(s_.V.size(), 0);
  for (const Tri& t : s_.F)
    for (int v : t) used[v] = 1;
  std::vector<Vec3> P;
  for (size_t v = 0; v < s_.V.size(); ++v)
    if (used[v]) P.push_back(s_.V[v]);
  note(repair_names::kUnreferencedVertices, static_cast<int>(s_.V.size() - P.size()));
  checkThickness(P);
}

SurfaceMesh Intake::toSurfaceMesh() const {
  std::vector<Point> pts;
  pts.reserve(s_.V.size());
  for (const Vec3& p : s_.V) pts.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::array<size_t, 3>> polys;
  polys.reserve(s_.F.size());
  for (const Tri& t : s_.F)
    polys.push_back(
        {static_cast<size_t>(t[0]), static_cast<size_t>(t[1]), static_cast<size_t>(t[2])});
  if (!PMP::is_polygon_soup_a_polygon_mesh(polys))
    throwInternal(src_ + ": the repaired soup is not a polygon mesh");
  SurfaceMesh sm;
  PMP::polygon_soup_to_polygon_mesh(pts, polys, sm);
  return sm;
}

void Intake::toSoup(const SurfaceMesh& m) {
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
}

void Intake::removeDegenerateFaces(SurfaceMesh& sm) {
  using Face = SurfaceMesh::Face_index;
  const double amin = opt_.degenerate_area_rel * diag_ * diag_;
  auto tiny = [&](Face f) {
    auto h = sm.halfedge(f);
    const Vec3 a = toVec(sm.point(sm.source(h))), b = toVec(sm.point(sm.target(h))),
               c = toVec(sm.point(sm.target(sm.next(h))));
    return 0.5 * (b - a).cross(c - a).norm() <= amin;
  };
  int degenerate = 0;
  for (auto f : sm.faces()) degenerate += tiny(f);
  if (degenerate == 0) return;
  const int before = static_cast<int>(sm.number_of_faces());
  if (!PMP::remove_degenerate_faces(sm))
    fail(std::to_string(degenerate) + " zero-area faces could not be removed");
  sm.collect_garbage();
  int fixed = before - static_cast<int>(sm.number_of_faces());
  // CGAL removes exactly flat faces; faces under the area threshold that are not exactly
  // flat (an autorefined sliver) go here: a needle's shortest edge is collapsed to its
  // midpoint, a cap's longest edge is flipped.
  for (int pass = 0; pass < 4; ++pass) {
    std::vector<Face> todo;
    for (auto f : sm.faces())
      if (tiny(f)) todo.push_back(f);
    if (todo.empty()) break;
    bool changed = false;
    for (Face f : todo) {
      if (sm.is_removed(f) || !tiny(f)) continue;
      auto h = sm.halfedge(f), shortest = h, longest = h;
      double lo = INFINITY, hi = -INFINITY;
      for (auto g : halfedges_around_face(h, sm)) {
        const double len = (toVec(sm.point(sm.target(g))) - toVec(sm.point(sm.source(g)))).norm();
        if (len < lo) lo = len, shortest = g;
        if (len > hi) hi = len, longest = g;
      }
      if (lo <= 1e-3 * hi) {
        if (!CGAL::Euler::does_satisfy_link_condition(sm.edge(shortest), sm)) continue;
        const Point mid =
            CGAL::midpoint(sm.point(sm.source(shortest)), sm.point(sm.target(shortest)));
        const auto v = CGAL::Euler::collapse_edge(sm.edge(shortest), sm);
        sm.point(v) = mid;
        changed = true;
        ++fixed;
      } else if (!sm.is_border(sm.edge(longest))) {
        // The flip must not create an edge that exists already.
        const auto a = sm.target(sm.next(longest)), b = sm.target(sm.next(sm.opposite(longest)));
        if (a == b || sm.halfedge(a, b) != SurfaceMesh::null_halfedge()) continue;
        CGAL::Euler::flip_edge(longest, sm);
        changed = true;
        ++fixed;
      }
    }
    sm.collect_garbage();
    if (!changed) break;
  }
  note(repair_names::kDegenerateFaces, fixed);
}

double Intake::orientOutward(SurfaceMesh& sm) {
  if (!CGAL::is_closed(sm)) throwInternal(src_ + ": the mesh is still open after hole filling");
  double volume = PMP::volume(sm);
  if (volume < 0) {
    PMP::reverse_face_orientations(sm);
    volume = -volume;
    note(repair_names::kReversedAll, static_cast<int>(sm.number_of_faces()));
  }
  return volume;
}

void Intake::finish(double volume, TriMesh& mesh) {
  Vec3 lo = Vec3::Constant(INFINITY), hi = -lo;
  for (const Vec3& p : s_.V) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double box = (hi - lo).prod();
  const Vec3 ext = scale_ * (hi - lo);
  if (volume <= opt_.min_volume_rel * box)
    fail("mesh encloses almost no volume: " + fmt(volume * std::pow(scale_, 3)) +
         " against a bounding box of " + fmt(ext.prod()) + " (" + fmt(ext.x()) + " x " +
         fmt(ext.y()) + " x " + fmt(ext.z()) + "); is it a double-sided sheet?");
  // Back to the input's unit and frame.
  mesh.V.resize(static_cast<int>(s_.V.size()), 3);
  for (size_t v = 0; v < s_.V.size(); ++v)
    mesh.V.row(static_cast<int>(v)) = toInput(s_.V[v]).transpose();
  mesh.F.resize(static_cast<int>(s_.F.size()), 3);
  for (size_t f = 0; f < s_.F.size(); ++f)
    mesh.F.row(static_cast<int>(f)) << s_.F[f][0], s_.F[f][1], s_.F[f][2];
  const double d = inputLength(diag_);
  report_.final_report = checkMesh(mesh, opt_.degenerate_area_rel * d * d);
  if (!report_.final_report.watertight() || report_.final_report.components != 1) {
    std::string p;
    for (const auto& q : report_.final_report.problems()) p += "; " + q;
    throwInternal(src_ + ": mesh intake left problems" + p);
  }
}

IntakeReport Intake::run(TriMesh& mesh) {
  const auto t0 = std::chrono::steady_clock::now();
  report_.source = src_;
  report_.input_vertices = mesh.numVertices();
  report_.input_faces = mesh.numFaces();
  // 1-7: the soup.
  checkInput(mesh);
  loadSoup(mesh);
  // The same body in another unit, vertex order or face order gives the same soup from here.
  normalize();
  canonicalize();
  mergeVertices();
  dropBadFaces();
  checkEdges();
  splitVertices();
  orientSoup();
  compact();
  canonicalize();  // all faces now point outward: flipped inputs give the same soup
  // 8: CGAL surface mesh repairs. Small holes are filled first: self-intersections are
  // repaired only on a closed surface.
  SurfaceMesh sm = toSurfaceMesh();
  removeDegenerateFaces(sm);
  note(repair_names::kStitchedEdges, static_cast<int>(PMP::stitch_borders(sm)));
  sm.collect_garbage();
  fillHoles(sm);
  checkSelfIntersections(sm, true);
  removeDegenerateFaces(sm);  // the repair can leave needles
  // 9: back to a soup for the component choice (deterministic face order).
  toSoup(sm);
  pickComponent();
  compact();
  // 10-11: holes left by the component choice, orientation, volume.
  sm = toSurfaceMesh();
  const int faces_before_fill = static_cast<int>(sm.number_of_faces());
  fillHoles(sm);
  if (static_cast<int>(sm.number_of_faces()) != faces_before_fill)
    checkSelfIntersections(sm, false);
  removeDegenerateFaces(sm);
  const double volume = orientOutward(sm);
  toSoup(sm);
  canonicalize();  // the same surface from any route (holes filled or not): the same numbering
  finish(volume, mesh);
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
