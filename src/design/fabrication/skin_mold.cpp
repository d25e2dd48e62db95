#include "design/fabrication/skin_mold.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "design/fabrication/mold_parting.h"
#include "mesh/mesh_boolean.h"
#include "mesh/mesh_check.h"
#include "mesh/mesh_repair.h"
#include "mesh/remove_slivers.h"
#include "mesh/signed_volume.h"

namespace skinbot::design::fabrication {
namespace {

/// Triangle soup builder over a shared vertex list.
struct MeshBuilder {
  std::vector<Vec3> V;
  std::vector<std::array<int, 3>> F;
  int add(const Vec3& p) {
    V.push_back(p);
    return static_cast<int>(V.size()) - 1;
  }
  /// Keeps only referenced vertices.
  TriMesh build() const {
    std::vector<int> map(V.size(), -1);
    int k = 0;
    for (const auto& f : F)
      for (const int v : f)
        if (map[static_cast<size_t>(v)] < 0) map[static_cast<size_t>(v)] = k++;
    TriMesh m;
    m.V.resize(k, 3);
    for (size_t v = 0; v < V.size(); ++v)
      if (map[v] >= 0) m.V.row(map[v]) = V[v].transpose();
    m.F.resize(static_cast<Eigen::Index>(F.size()), 3);
    for (size_t f = 0; f < F.size(); ++f)
      for (int c = 0; c < 3; ++c)
        m.F(static_cast<Eigen::Index>(f), c) =
            map[static_cast<size_t>(F[f][static_cast<size_t>(c)])];
    return m;
  }
};

TriMesh boxMesh(const Vec3& lo, const Vec3& hi) {
  MeshBuilder b;
  for (int k = 0; k < 8; ++k)
    b.add(Vec3(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z()));
  b.F = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
         {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return b.build();
}

/// Closed n-gon prism around the segment a-b.
void addCylinder(MeshBuilder& b, const Vec3& a, const Vec3& c, double r, int n) {
  const Vec3 axis = (c - a).normalized();
  const Vec3 u = axis.unitOrthogonal(), w = axis.cross(u);
  const int ca = b.add(a), cc = b.add(c);
  std::vector<int> ra, rc;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * std::numbers::pi * k / n;
    const Vec3 d = r * (std::cos(t) * u + std::sin(t) * w);
    ra.push_back(b.add(a + d));
    rc.push_back(b.add(c + d));
  }
  for (int k = 0; k < n; ++k) {
    const int k1 = (k + 1) % n;
    const size_t i = static_cast<size_t>(k), j = static_cast<size_t>(k1);
    b.F.push_back({ca, ra[j], ra[i]});
    b.F.push_back({cc, rc[i], rc[j]});
    b.F.push_back({ra[i], ra[j], rc[j]});
    b.F.push_back({ra[i], rc[j], rc[i]});
  }
}

/// UV sphere with an odd number of latitude bands (no ring on the equator).
void addSphere(MeshBuilder& b, const Vec3& c, double r, int nlat = 9, int nlon = 16) {
  const int north = b.add(c + Vec3(0, 0, r)), south = b.add(c - Vec3(0, 0, r));
  std::vector<std::vector<int>> ring;
  for (int i = 1; i < nlat; ++i) {
    const double th = std::numbers::pi * i / nlat;
    std::vector<int> row;
    for (int j = 0; j < nlon; ++j) {
      const double ph = 2 * std::numbers::pi * j / nlon;
      row.push_back(b.add(
          c + r * Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th))));
    }
    ring.push_back(row);
  }
  for (int j = 0; j < nlon; ++j) {
    const size_t a = static_cast<size_t>(j), n = static_cast<size_t>((j + 1) % nlon);
    b.F.push_back({north, ring.front()[a], ring.front()[n]});
    b.F.push_back({south, ring.back()[n], ring.back()[a]});
    for (size_t i = 0; i + 1 < ring.size(); ++i) {
      b.F.push_back({ring[i][a], ring[i + 1][a], ring[i + 1][n]});
      b.F.push_back({ring[i][a], ring[i + 1][n], ring[i][n]});
    }
  }
}

Vec3 volumeCentroid(const TriMesh& m) {
  Vec3 s = Vec3::Zero();
  double vol = 0;
  for (int f = 0; f < m.numFaces(); ++f) {
    const Vec3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const double v = mesh::tetSignedVolume(Vec3::Zero(), a, b, c);
    vol += v;
    s += v * (a + b + c) / 4.0;
  }
  return s / vol;
}

/// Number of faces of m (excluding those touching vertex `skip`) the upward ray from p crosses.
int rayUpCrossings(const TriMesh& m, const Vec3& p, int skip) {
  int count = 0;
  for (int f = 0; f < m.numFaces(); ++f) {
    if (m.F(f, 0) == skip || m.F(f, 1) == skip || m.F(f, 2) == skip) continue;
    const Vec2 a = m.V.row(m.F(f, 0)).head<2>(), b = m.V.row(m.F(f, 1)).head<2>(),
               c = m.V.row(m.F(f, 2)).head<2>();
    const Vec2 q = p.head<2>();
    auto cross = [](const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); };
    const double d0 = cross(b - a, q - a), d1 = cross(c - b, q - b), d2 = cross(a - c, q - c);
    const bool inside = (d0 >= 0 && d1 >= 0 && d2 >= 0) || (d0 <= 0 && d1 <= 0 && d2 <= 0);
    if (!inside) continue;
    const double area = d0 + d1 + d2;
    if (std::abs(area) < 1e-300) continue;
    const double z =
        (d1 * m.V(m.F(f, 0), 2) + d2 * m.V(m.F(f, 1), 2) + d0 * m.V(m.F(f, 2), 2)) / area;
    if (z > p.z()) ++count;
  }
  return count;
}

/// Triangulates the cap over `loop` (rows of S.V, the cut faces traverse it a -> b) by ear
/// clipping in the loop's mean plane; triangles traverse it b -> a (outward for the solid
/// on the loop's left). Ears whose new edge is already an edge of S (`edges`, undirected,
/// smaller index first) are skipped, so the cap never duplicates a surface triangle.
/// Returns false if the projected loop is not a simple polygon.
bool earClip(const TriMesh& S, const std::vector<int>& loop,
             const std::set<std::pair<int, int>>& edges, std::vector<std::array<int, 3>>& out,
             Vec3& normal) {
  std::vector<int> poly(loop.rbegin(), loop.rend());
  const size_t n = poly.size();
  Vec3 area = Vec3::Zero();
  for (size_t k = 0; k < n; ++k)
    area += 0.5 * Vec3(S.V.row(poly[k])).cross(Vec3(S.V.row(poly[(k + 1) % n])));
  if (area.norm() <= 0) return false;
  normal = area.normalized();
  const Vec3 u = normal.unitOrthogonal(), w = normal.cross(u);
  std::vector<Vec2> p(n);
  for (size_t k = 0; k < n; ++k) {
    const Vec3 x = S.V.row(poly[k]).transpose();
    p[k] = Vec2(x.dot(u), x.dot(w));
  }
  auto cross = [](const Vec2& a, const Vec2& b, const Vec2& c) {
    return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  };
  std::vector<size_t> idx(n);
  for (size_t k = 0; k < n; ++k) idx[k] = k;
  while (idx.size() > 3) {
    const size_t m = idx.size();
    // The ear with the largest smallest angle proxy: convex, empty, best-shaped first.
    size_t best = m;
    double best_q = -1;
    for (size_t k = 0; k < m; ++k) {
      const size_t i0 = idx[(k + m - 1) % m], i1 = idx[k], i2 = idx[(k + 1) % m];
      const double c = cross(p[i0], p[i1], p[i2]);
      if (c <= 0) continue;
      if (m > 3 && edges.count({std::min(poly[i0], poly[i2]), std::max(poly[i0], poly[i2])}))
        continue;
      bool empty = true;
      for (size_t j = 0; j < m && empty; ++j) {
        const size_t q = idx[j];
        if (q == i0 || q == i1 || q == i2) continue;
        empty = !(cross(p[i0], p[i1], p[q]) >= 0 && cross(p[i1], p[i2], p[q]) >= 0 &&
                  cross(p[i2], p[i0], p[q]) >= 0);
      }
      if (!empty) continue;
      const double e = std::max({(p[i1] - p[i0]).squaredNorm(), (p[i2] - p[i1]).squaredNorm(),
                                 (p[i0] - p[i2]).squaredNorm()});
      const double q = c / e;
      if (q > best_q) best_q = q, best = k;
    }
    if (best == m) return false;
    out.push_back({poly[idx[(best + m - 1) % m]], poly[idx[best]], poly[idx[(best + 1) % m]]});
    idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(best));
  }
  if (cross(p[idx[0]], p[idx[1]], p[idx[2]]) <= 0) return false;
  out.push_back({poly[idx[0]], poly[idx[1]], poly[idx[2]]});
  return true;
}

/// Cap of an inner seam loop: ear clipping in the loop's mean plane, or (a loop that is not
/// simple in that plane, e.g. across a fold of the skin) CGAL's minimal-area hole patch. A
/// cap must not repeat an edge of the piece's surface: a patch chord that does is split at
/// a point moved a tenth of the way to the loop's centre, appended to `extra` (cap indices
/// >= #S.V refer to it).
bool capTriangles(const TriMesh& S, const std::vector<int>& loop,
                  const std::set<std::pair<int, int>>& edges, std::vector<std::array<int, 3>>& out,
                  Vec3& normal, std::vector<Vec3>& extra, int first_extra) {
  out.clear();
  if (earClip(S, loop, edges, out, normal)) return true;
  out.clear();
  const std::vector<int> poly(loop.rbegin(), loop.rend());
  std::vector<Vec3> pts;
  Vec3 centre = Vec3::Zero();
  for (int v : poly) pts.emplace_back(S.V.row(v).transpose()), centre += pts.back();
  centre /= static_cast<double>(pts.size());
  Vec3 area = Vec3::Zero();
  for (size_t k = 0; k < pts.size(); ++k) area += 0.5 * pts[k].cross(pts[(k + 1) % pts.size()]);
  if (!(area.norm() > 0)) return false;
  normal = area.normalized();
  const auto tris = mesh::triangulatePolyline(pts);
  if (tris.size() + 2 != pts.size()) return false;
  const int n = static_cast<int>(poly.size());
  for (const auto& t : tris)
    out.push_back({poly[static_cast<size_t>(t[0])], poly[static_cast<size_t>(t[1])],
                   poly[static_cast<size_t>(t[2])]});
  auto isChordOnSurface = [&](int pa, int pb) {
    if (pa >= S.numVertices() || pb >= S.numVertices()) return false;
    const auto ia = std::find(poly.begin(), poly.end(), pa) - poly.begin();
    const auto ib = std::find(poly.begin(), poly.end(), pb) - poly.begin();
    const bool loop_edge = (ia + 1) % n == ib || (ib + 1) % n == ia;
    return !loop_edge && edges.count({std::min(pa, pb), std::max(pa, pb)}) > 0;
  };
  for (bool again = true; again;) {
    again = false;
    for (size_t i = 0; i < out.size() && !again; ++i)
      for (int k = 0; k < 3 && !again; ++k) {
        const int a = out[i][static_cast<size_t>(k)], b = out[i][static_cast<size_t>((k + 1) % 3)];
        if (!isChordOnSurface(a, b)) continue;
        // The other cap triangle on this chord has it as (b, a).
        size_t j = out.size();
        int kj = -1;
        for (size_t q = 0; q < out.size() && j == out.size(); ++q)
          for (int m = 0; m < 3; ++m)
            if (out[q][static_cast<size_t>(m)] == b && out[q][static_cast<size_t>((m + 1) % 3)] == a)
              j = q, kj = m;
        if (j == out.size()) return false;
        const Vec3 pa = S.V.row(a).transpose(), pb = S.V.row(b).transpose();
        const Vec3 mid = 0.5 * (pa + pb);
        extra.push_back(mid + 0.1 * (centre - mid));
        const int m = first_extra + static_cast<int>(extra.size()) - 1;
        const int x = out[i][static_cast<size_t>((k + 2) % 3)];
        const int y = out[j][static_cast<size_t>((kj + 2) % 3)];
        out[i] = {a, m, x};
        out[j] = {b, m, y};
        out.push_back({m, b, x});
        out.push_back({m, a, y});
        again = true;
      }
  }
  return true;
}


}  // namespace

SkinMold buildSkinMold(const SkinPiece& piece, const SkinMoldOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!(opt.wall_m > 0) || !(opt.key_radius_m > 0) || !(opt.key_radius_m < 0.5 * opt.wall_m))
    throwBadInput("SkinMoldOptions: need wall_m > 0 and 0 < key_radius_m < wall_m / 2 (got " +
                  std::to_string(opt.wall_m) + ", " + std::to_string(opt.key_radius_m) + " m)");
  if (!(opt.sprue_diameter_m > 0) || !(opt.vent_diameter_m > 0) || opt.max_vents < 0 ||
      !(opt.vent_spacing_m >= 0) || !(opt.handle_radius_m > 0) || !(opt.handle_out_m > 0) ||
      opt.cylinder_segments < 6 || !(opt.parting_clearance_m >= 0) ||
      !(opt.max_channel_tilt_deg > 0 && opt.max_channel_tilt_deg < 90))
    throwBadInput(
        "SkinMoldOptions: channel/handle sizes must be > 0, max_vents >= 0, "
        "cylinder_segments >= 6, max_channel_tilt_deg in (0, 90)");
  if (piece.seam_loops.empty())
    throwBadInput("buildSkinMold: piece '" + piece.name +
                  "' has no seam (a closed skin needs no cut)");
  SkinMold mold;
  mold.piece = piece.name;
  const TriMesh& S = piece.surface;
  const int nv = S.numVertices();

  // ---- outer solid (outer skin + cut faces) and core (inner skin), both closed by the same
  // fan caps over the inner seam loops: piece + core = outer solid exactly ----
  MeshBuilder outer, core;
  for (int v = 0; v < nv; ++v) {
    outer.add(S.V.row(v).transpose());
    core.add(S.V.row(v).transpose());
  }
  for (int f = 0; f < S.numFaces(); ++f) {
    const std::array<int, 3> tri = {S.F(f, 0), S.F(f, 1), S.F(f, 2)};
    if (piece.surface_face_kind[f] == static_cast<int>(PieceFaceKind::kInner))
      core.F.push_back({tri[0], tri[2], tri[1]});
    else
      outer.F.push_back(tri);
  }
  std::set<std::pair<int, int>> surface_edges;
  for (int f = 0; f < S.numFaces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = S.F(f, k), b = S.F(f, (k + 1) % 3);
      surface_edges.insert({std::min(a, b), std::max(a, b)});
    }
  int largest_cap = -1;
  double largest_area = -1;
  std::vector<Vec3> cap_centre, cap_normal;
  for (size_t l = 0; l < piece.seam_loops.size(); ++l) {
    const std::vector<int>& loop = piece.inner_seam_loops[l];
    Vec3 c = Vec3::Zero();
    for (const int v : loop) c += S.V.row(v).transpose();
    c /= static_cast<double>(loop.size());
    std::vector<std::array<int, 3>> cap;
    Vec3 nrm;
    std::vector<Vec3> extra;
    const bool capped = capTriangles(S, loop, surface_edges, cap, nrm, extra,
                                     static_cast<int>(outer.V.size()));
    for (const Vec3& p : extra) {
      outer.add(p);
      core.add(p);
    }
    if (!capped)
      throwNumerical("buildSkinMold: piece '" + piece.name + "': inner seam loop " +
                     std::to_string(l) + " (" + std::to_string(loop.size()) +
                     " vertices) cannot be capped: it is not simple in its plane and CGAL's hole "
                     "patch repeats a surface edge that cannot be split");
    Vec3 area = Vec3::Zero();
    for (const auto& t : cap) {
      const Vec3 a = outer.V[static_cast<size_t>(t[0])], b = outer.V[static_cast<size_t>(t[1])],
                 d = outer.V[static_cast<size_t>(t[2])];
      area += 0.5 * (b - a).cross(d - a);
    }
    outer.F.insert(outer.F.end(), cap.begin(), cap.end());
    core.F.insert(core.F.end(), cap.begin(), cap.end());
    cap_centre.push_back(c);
    cap_normal.push_back(nrm);
    if (area.norm() > largest_area) largest_area = area.norm(), largest_cap = static_cast<int>(l);
  }
  mold.outer_solid = outer.build();
  TriMesh core_solid = core.build();

  // ---- parting plane: least undercut axis through the centroid ----
  const TriMesh& O = mold.outer_solid;
  const Vec3 centroid = volumeCentroid(O);
  for (int axis = 0; axis < 3; ++axis) {
    double undercut = 0;
    for (int f = 0; f < O.numFaces(); ++f) {
      const Vec3 a = O.V.row(O.F(f, 0)), b = O.V.row(O.F(f, 1)), c = O.V.row(O.F(f, 2));
      const Vec3 an = 0.5 * (b - a).cross(c - a);  // area-weighted normal
      const double side = ((a + b + c) / 3.0)[axis] >= centroid[axis] ? 1.0 : -1.0;
      undercut += std::max(0.0, -side * an[axis]);
    }
    mold.undercut_area_m2[static_cast<size_t>(axis)] = undercut;
  }
  mold.parting_axis = static_cast<int>(
      std::min_element(mold.undercut_area_m2.begin(), mold.undercut_area_m2.end()) -
      mold.undercut_area_m2.begin());
  const int ax = mold.parting_axis;

  // ---- block ----
  mold.block_min_W = O.V.colwise().minCoeff().transpose() - Vec3::Constant(opt.wall_m);
  mold.block_max_W = O.V.colwise().maxCoeff().transpose() + Vec3::Constant(opt.wall_m);
  const Vec3 lo = mold.block_min_W, hi = mold.block_max_W;
  mold.block_volume_m3 = (hi - lo).prod();

  // ---- handle through the largest cap ----
  {
    const size_t l = static_cast<size_t>(largest_cap);
    const Vec3 c = cap_centre[l], nrm = cap_normal[l];
    double r_in = std::numeric_limits<double>::infinity();
    for (const int v : piece.inner_seam_loops[l])
      r_in = std::min(r_in, (S.V.row(v).transpose() - c).norm());
    mold.handle.radius_m = std::min(opt.handle_radius_m, 0.5 * r_in);
    double t_exit = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      if (std::abs(nrm[k]) < 1e-12) continue;
      t_exit = std::min(t_exit, ((nrm[k] > 0 ? hi[k] : lo[k]) - c[k]) / nrm[k]);
    }
    mold.handle.p_start_W = c - 0.5 * piece.min_thickness_m * nrm;
    mold.handle.p_end_W = c + (t_exit + opt.handle_out_m) * nrm;
  }

  // ---- sprue and vents: vertical, from outer-skin vertices facing up ----
  std::vector<Vec3> normal(static_cast<size_t>(nv), Vec3::Zero());
  std::vector<bool> is_outer(static_cast<size_t>(nv), false),
      on_seam(static_cast<size_t>(nv), false);
  std::vector<double> ring_max_z(static_cast<size_t>(nv), -std::numeric_limits<double>::infinity());
  for (int f = 0; f < S.numFaces(); ++f) {
    if (piece.surface_face_kind[f] != static_cast<int>(PieceFaceKind::kOuter)) continue;
    const Vec3 a = S.V.row(S.F(f, 0)), b = S.V.row(S.F(f, 1)), c = S.V.row(S.F(f, 2));
    const Vec3 an = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) {
      normal[static_cast<size_t>(S.F(f, k))] += an;
      is_outer[static_cast<size_t>(S.F(f, k))] = true;
    }
  }
  for (const auto& loop : piece.seam_loops)
    for (const int v : loop) on_seam[static_cast<size_t>(v)] = true;
  // Highest neighbour off the seam (the seam's rim is not a place for a channel).
  for (int f = 0; f < S.numFaces(); ++f) {
    if (piece.surface_face_kind[f] != static_cast<int>(PieceFaceKind::kOuter)) continue;
    for (int k = 0; k < 3; ++k)
      for (int j = 1; j < 3; ++j) {
        const int nb = S.F(f, (k + j) % 3);
        if (!on_seam[static_cast<size_t>(nb)])
          ring_max_z[static_cast<size_t>(S.F(f, k))] =
              std::max(ring_max_z[static_cast<size_t>(S.F(f, k))], S.V(nb, 2));
      }
  }
  const double cos_tilt = std::cos(opt.max_channel_tilt_deg * std::numbers::pi / 180.0);
  // Channels start this far inside the outer solid so they cut through the skin surface
  // (a channel starting on it touches a local maximum in one point: a non-manifold vertex of
  // the mold half). Half the thinnest column, but at least 0.5 mm: a piece with a
  // thin-clamped column (thickness ~0) would otherwise start its channels on the surface;
  // deeper is harmless, the outer solid includes the hollow.
  const double depth = std::max(0.5 * piece.min_thickness_m, 5e-4);
  const double top = hi.z() + opt.handle_out_m;
  // O's vertex indices equal S's for referenced outer vertices: O was built from S's rows,
  // keeping only referenced ones in order, so map S -> O by position order.
  std::vector<int> s_to_o(static_cast<size_t>(nv), -1);
  {
    int k = 0;
    std::vector<bool> used(static_cast<size_t>(nv), false);
    for (int f = 0; f < S.numFaces(); ++f)
      if (piece.surface_face_kind[f] == static_cast<int>(PieceFaceKind::kOuter))
        for (int c = 0; c < 3; ++c) used[static_cast<size_t>(S.F(f, c))] = true;
    for (int v = 0; v < nv; ++v)
      if (used[static_cast<size_t>(v)]) s_to_o[static_cast<size_t>(v)] = k++;
  }
  auto channelOk = [&](int v) {
    const Vec3 n = normal[static_cast<size_t>(v)].normalized();
    return is_outer[static_cast<size_t>(v)] && !on_seam[static_cast<size_t>(v)] &&
           n.z() >= cos_tilt &&
           rayUpCrossings(O, S.V.row(v).transpose(), s_to_o[static_cast<size_t>(v)]) == 0;
  };
  auto channelAt = [&](int v, double radius) {
    MoldCylinder m;
    const Vec3 p = S.V.row(v).transpose();
    m.p_start_W = p - depth * normal[static_cast<size_t>(v)].normalized();
    m.p_end_W = Vec3(m.p_start_W.x(), m.p_start_W.y(), top);
    m.radius_m = radius;
    return m;
  };
  std::vector<int> order(static_cast<size_t>(nv));
  for (int v = 0; v < nv; ++v) order[static_cast<size_t>(v)] = v;
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const double da = (S.V.row(a).head<2>() - centroid.head<2>().transpose()).norm();
    const double db = (S.V.row(b).head<2>() - centroid.head<2>().transpose()).norm();
    return da != db ? da < db : a < b;
  });
  int sprue_vertex = -1;
  for (const int v : order)
    if (channelOk(v)) {
      sprue_vertex = v;
      break;
    }
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return S.V(a, 2) != S.V(b, 2) ? S.V(a, 2) > S.V(b, 2) : a < b; });
  if (sprue_vertex < 0)  // no skin facing up (a hanging limb): the highest point off the seam
    for (const int v : order) {
      if (!is_outer[static_cast<size_t>(v)] || on_seam[static_cast<size_t>(v)]) continue;
      // From inside the rubber straight up, leaving the outer solid once (through the cut).
      const Vec3 start =
          S.V.row(v).transpose() - depth * normal[static_cast<size_t>(v)].normalized();
      if (rayUpCrossings(O, start, -1) == 1) {
        sprue_vertex = v;
        break;
      }
    }
  if (sprue_vertex < 0)
    throwNumerical("buildSkinMold: piece '" + piece.name +
                   "' has no outer-skin vertex facing up (within max_channel_tilt_deg) with a free "
                   "way up for the sprue");
  mold.sprue = channelAt(sprue_vertex, 0.5 * opt.sprue_diameter_m);
  std::vector<Vec3> entries = {S.V.row(sprue_vertex).transpose()};
  for (const int v : order) {
    if (static_cast<int>(mold.vents.size()) >= opt.max_vents) break;
    if (S.V(v, 2) < ring_max_z[static_cast<size_t>(v)]) continue;  // not a local maximum
    const Vec3 p = S.V.row(v).transpose();
    bool far = true;
    for (const Vec3& e : entries) far = far && (e - p).norm() >= opt.vent_spacing_m;
    if (!far || !channelOk(v)) continue;
    mold.vents.push_back(channelAt(v, 0.5 * opt.vent_diameter_m));
    entries.push_back(p);
  }
  if (mold.vents.empty() && opt.max_vents > 0)  // no free local maximum: the highest free point
    for (const int v : order)
      if (v != sprue_vertex && channelOk(v) &&
          (S.V.row(v) - S.V.row(sprue_vertex)).norm() >=
              0.5 * (opt.sprue_diameter_m + opt.vent_diameter_m) + opt.wall_m / 4) {
        mold.vents.push_back(channelAt(v, 0.5 * opt.vent_diameter_m));
        break;
      }

  // ---- cutters; the parting offset clear of every vertex, keys and halves below ----
  std::vector<mesh::BooleanStep> cavity_steps;
  cavity_steps.push_back({mesh::BooleanOp::kDifference, mold.outer_solid, "outer solid"});
  auto cylinder = [&](const MoldCylinder& m) {
    MeshBuilder b;
    addCylinder(b, m.p_start_W, m.p_end_W, m.radius_m, opt.cylinder_segments);
    return b.build();
  };
  const TriMesh handle_mesh = cylinder(mold.handle);
  cavity_steps.push_back({mesh::BooleanOp::kDifference, handle_mesh, "handle"});
  cavity_steps.push_back({mesh::BooleanOp::kDifference, cylinder(mold.sprue), "sprue"});
  for (const MoldCylinder& v : mold.vents)
    cavity_steps.push_back({mesh::BooleanOp::kDifference, cylinder(v), "vent"});
  std::vector<const TriMesh*> parting_meshes = {&O};
  for (const mesh::BooleanStep& st : cavity_steps) parting_meshes.push_back(&st.tool);
  const std::string what = "mold of piece '" + piece.name + "'";
  // The core's cap fans (and, rounded, the cavity) can carry tiny self-intersections where a
  // cap meets the inner skin, away from every cut: corefinement copes with them, and every
  // part is checked watertight below (a new parting offset is tried when one is not).
  mesh::BooleanOptions bopt;
  bopt.check_self_intersections = false;
  const TriMesh cavity =
      mesh::applyBooleans(boxMesh(lo, hi), cavity_steps, "cavity block of the " + what, bopt);
  // Rounding the exact halves can leave zero-area slivers that no cleanup removes; a parting
  // plane a little to the side avoids the coincidence that made them.
  std::vector<std::pair<double, double>> avoid = selfIntersectionBands(mold.outer_solid, ax);
  for (const auto& band : selfIntersectionBands(core_solid, ax)) avoid.push_back(band);
  for (int attempt = 0; attempt < 3; ++attempt) {
    const double shift = attempt == 0 ? 0.0 : (attempt == 1 ? 1.0 : -1.0) * 2.3e-3;
    mold.parting_offset_m =
        partingOffset(parting_meshes, ax, centroid[ax] + shift, opt.parting_clearance_m, avoid);
    mold.key_centres_W.clear();
    // Keys at the parting face's corners.
    mold.key_radius_m = opt.key_radius_m;
    const int u = (ax + 1) % 3, w = (ax + 2) % 3;
    const double inset = 0.5 * opt.wall_m;
    MeshBuilder keys;
    for (int k = 0; k < 4; ++k) {
      Vec3 c;
      c[ax] = mold.parting_offset_m;
      c[u] = k & 1 ? hi[u] - inset : lo[u] + inset;
      c[w] = k & 2 ? hi[w] - inset : lo[w] + inset;
      mold.key_centres_W.push_back(c);
      addSphere(keys, c, opt.key_radius_m);
    }
    const TriMesh key_mesh = keys.build();

    const Vec3 pad = Vec3::Constant(opt.wall_m);
    Vec3 a_hi = hi + pad, b_lo = lo - pad;
    a_hi[ax] = mold.parting_offset_m;
    b_lo[ax] = mold.parting_offset_m;
    // A rounded cavity can pass through itself where this plane cuts it (CGAL then refuses
    // the corefinement): the next parting plane is tried, and the last failure is reported.
    try {
    mold.half_a = mesh::applyBooleans(
        cavity,
        {{mesh::BooleanOp::kIntersection, boxMesh(lo - pad, a_hi), "half space A"},
         {mesh::BooleanOp::kUnion, key_mesh, "keys"}},
        "half A of the " + what, bopt);
    mold.half_b = mesh::applyBooleans(
        cavity,
        {{mesh::BooleanOp::kIntersection, boxMesh(b_lo, hi + pad), "half space B"},
         {mesh::BooleanOp::kDifference, key_mesh, "key sockets"}},
        "half B of the " + what, bopt);
    mold.core = mesh::applyBooleans(core_solid, {{mesh::BooleanOp::kUnion, handle_mesh, "handle"}},
                                    "core of the " + what, bopt);
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::kNumerical || attempt == 2) throw;
      continue;
    }
    // Rounding the exact results can leave needle faces of zero area (seen on the monster's and
    // lizard's torso halves): clean them as the STL will hold them.
    for (TriMesh* m : {&mold.half_a, &mold.half_b, &mold.core}) mesh::cleanRoundedBoolean(*m);

    bool clean = true;
    for (const TriMesh* m : {&mold.half_a, &mold.half_b, &mold.core})
      clean = clean && mesh::checkMesh(*m).watertight();
    if (clean) break;
  }
  mold.build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return mold;
}

}  // namespace skinbot::design::fabrication
