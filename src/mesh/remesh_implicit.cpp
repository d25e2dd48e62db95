#include "mesh/remesh_implicit.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "mesh/mesh_check.h"
#include "mesh/mesh_implicit.h"

namespace skinbot::mesh {
namespace {

using Face = std::array<int, 3>;

/// Vertex classes on a shape with a flat sole: free (on the blended primitives), on the
/// sole plane, or on the sole's rim (both).
enum Rank { kFree = 0, kPlane = 1, kCrease = 2 };

/// Projection onto the level set, the sole plane and the sole rim.
struct Projector {
  const ImplicitShape& shape;
  ImplicitShape no_floor;  ///< the blended primitives without the floor cut
  bool has_floor = false;
  double floor = 0;
  double grad_step = 1e-4;
  double max_step = 0.01;

  Projector(const ImplicitShape& s, double L) : shape(s), no_floor(s) {
    no_floor.floor_z_m.reset();
    has_floor = s.floor_z_m.has_value();
    floor = has_floor ? *s.floor_z_m : 0.0;
    grad_step = 0.01 * L;
    max_step = L;
  }
  /// Newton steps onto f = 0 of `f` (x, y only when `planar`).
  Vec3 newton(const ImplicitShape& f, Vec3 p, bool planar) const {
    for (int it = 0; it < 6; ++it) {
      const double v = f.eval(p);
      if (std::abs(v) < 1e-9 * max_step) break;
      Vec3 g = f.gradient(p, grad_step);
      if (planar) g.z() = 0;
      const double g2 = g.squaredNorm();
      if (g2 < 1e-12) break;
      Vec3 step = v * g / g2;
      if (step.norm() > max_step) step *= max_step / step.norm();
      p -= step;
      if (planar) p.z() = floor;
    }
    return p;
  }
  [[nodiscard]] Vec3 project(const Vec3& p, Rank r) const {
    if (r == kFree) return newton(shape, p, false);
    Vec3 q = p;
    q.z() = floor;
    if (r == kPlane) return q;
    return newton(no_floor, q, true);
  }
};

class DynMesh {
 public:
  std::vector<Vec3> V;
  std::vector<Face> F;
  std::vector<char> f_alive, v_alive;
  std::vector<std::vector<int>> vf;  ///< vertex -> incident alive faces
  bool has_floor = false;
  double floor = 0;

  DynMesh(const TriMesh& m, bool with_floor, double floor_z)
      : has_floor(with_floor), floor(floor_z) {
    V.resize(static_cast<size_t>(m.numVertices()));
    for (int v = 0; v < m.numVertices(); ++v) V[static_cast<size_t>(v)] = m.V.row(v).transpose();
    F.resize(static_cast<size_t>(m.numFaces()));
    vf.resize(V.size());
    for (int f = 0; f < m.numFaces(); ++f) {
      F[static_cast<size_t>(f)] = {m.F(f, 0), m.F(f, 1), m.F(f, 2)};
      for (int c = 0; c < 3; ++c) vf[static_cast<size_t>(m.F(f, c))].push_back(f);
    }
    f_alive.assign(F.size(), 1);
    v_alive.assign(V.size(), 1);
  }

  [[nodiscard]] Vec3 normal(const Face& f) const {
    return (V[f[1]] - V[f[0]]).cross(V[f[2]] - V[f[0]]);
  }
  [[nodiscard]] Vec3 normal(int f) const { return normal(F[static_cast<size_t>(f)]); }
  [[nodiscard]] int valence(int v) const {
    return static_cast<int>(vf[static_cast<size_t>(v)].size());
  }

  [[nodiscard]] bool onPlane(int v) const {
    return has_floor && std::abs(V[static_cast<size_t>(v)].z() - floor) <= 1e-9;
  }
  [[nodiscard]] bool soleFace(int f) const {
    const Face& t = F[static_cast<size_t>(f)];
    return onPlane(t[0]) && onPlane(t[1]) && onPlane(t[2]);
  }
  [[nodiscard]] Rank rank(int v) const {
    if (!onPlane(v)) return kFree;
    for (int f : vf[static_cast<size_t>(v)])
      if (!soleFace(f)) return kCrease;
    return kPlane;
  }

  /// The faces holding edge (a, b): f1 traverses a -> b, f2 b -> a. False unless exactly two.
  bool edgeFaces(int a, int b, int& f1, int& f2) const {
    f1 = f2 = -1;
    int n = 0;
    for (int f : vf[static_cast<size_t>(a)]) {
      const Face& t = F[static_cast<size_t>(f)];
      for (int c = 0; c < 3; ++c) {
        if (t[c] == a && t[(c + 1) % 3] == b) f1 = f, ++n;
        if (t[c] == b && t[(c + 1) % 3] == a) f2 = f, ++n;
      }
    }
    return n == 2 && f1 >= 0 && f2 >= 0;
  }
  [[nodiscard]] int opposite(int f, int a, int b) const {
    for (int v : F[static_cast<size_t>(f)])
      if (v != a && v != b) return v;
    return -1;
  }
  [[nodiscard]] bool creaseEdge(int f1, int f2) const { return soleFace(f1) != soleFace(f2); }

  [[nodiscard]] std::vector<int> neighbours(int v) const {
    std::vector<int> n;
    for (int f : vf[static_cast<size_t>(v)])
      for (int u : F[static_cast<size_t>(f)])
        if (u != v) n.push_back(u);
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
    return n;
  }

  [[nodiscard]] std::vector<std::pair<int, int>> edges() const {
    std::vector<std::pair<int, int>> e;
    e.reserve(F.size() * 3 / 2 + 1);
    for (size_t f = 0; f < F.size(); ++f) {
      if (!f_alive[f]) continue;
      for (int c = 0; c < 3; ++c) {
        const int a = F[f][c], b = F[f][(c + 1) % 3];
        if (a < b) e.emplace_back(a, b);
      }
    }
    std::sort(e.begin(), e.end());
    return e;
  }

  /// True if moving v to p keeps every incident face non-degenerate and within the
  /// normal-change limit (cosine `cos_lim`) of its current normal.
  [[nodiscard]] bool ringOk(int v, const Vec3& p, double cos_lim, double min_area2, int skip1 = -1,
                            int skip2 = -1, int replace_by = -1) const {
    for (int f : vf[static_cast<size_t>(v)]) {
      if (f == skip1 || f == skip2) continue;
      Face t = F[static_cast<size_t>(f)];
      const Vec3 n_old = normal(t);
      Vec3 q[3];
      for (int c = 0; c < 3; ++c) q[c] = t[c] == v ? p : V[static_cast<size_t>(t[c])];
      if (replace_by >= 0)
        for (int c = 0; c < 3; ++c)
          if (t[c] == replace_by) return false;  // face would hold the edge twice
      const Vec3 n_new = (q[1] - q[0]).cross(q[2] - q[0]);
      if (n_new.squaredNorm() < min_area2) return false;
      if (n_new.dot(n_old) < cos_lim * n_new.norm() * n_old.norm()) return false;
    }
    return true;
  }

  void removeFromVf(int v, int f) {
    auto& l = vf[static_cast<size_t>(v)];
    l.erase(std::find(l.begin(), l.end(), f));
  }

  int addFace(const Face& t) {
    F.push_back(t);
    f_alive.push_back(1);
    const int id = static_cast<int>(F.size()) - 1;
    return id;
  }

  /// Splits edge (a, b) (faces f1 = a->b->c, f2 = b->a->d) at p.
  void split(int a, int b, int f1, int f2, const Vec3& p) {
    const int c = opposite(f1, a, b), d = opposite(f2, a, b);
    V.push_back(p);
    v_alive.push_back(1);
    vf.emplace_back();
    const int m = static_cast<int>(V.size()) - 1;
    F[static_cast<size_t>(f1)] = {a, m, c};
    const int n1 = addFace({m, b, c});
    F[static_cast<size_t>(f2)] = {b, m, d};
    const int n2 = addFace({m, a, d});
    removeFromVf(b, f1);
    vf[static_cast<size_t>(b)].push_back(n1);
    vf[static_cast<size_t>(c)].push_back(n1);
    removeFromVf(a, f2);
    vf[static_cast<size_t>(a)].push_back(n2);
    vf[static_cast<size_t>(d)].push_back(n2);
    vf[static_cast<size_t>(m)] = {f1, n1, f2, n2};
  }

  /// Removes vertex a by merging it into b (faces f1, f2 of edge ab disappear).
  void collapse(int a, int b, int f1, int f2) {
    for (int f : {f1, f2}) {
      f_alive[static_cast<size_t>(f)] = 0;
      for (int u : F[static_cast<size_t>(f)])
        if (u != a) removeFromVf(u, f);
    }
    for (int f : vf[static_cast<size_t>(a)]) {
      if (f == f1 || f == f2) continue;
      for (int& u : F[static_cast<size_t>(f)])
        if (u == a) u = b;
      vf[static_cast<size_t>(b)].push_back(f);
    }
    vf[static_cast<size_t>(a)].clear();
    v_alive[static_cast<size_t>(a)] = 0;
  }

  /// Flips edge (a, b) of faces f1 = a->b->c, f2 = b->a->d to (c, d).
  void flip(int a, int b, int f1, int f2) {
    const int c = opposite(f1, a, b), d = opposite(f2, a, b);
    F[static_cast<size_t>(f1)] = {c, a, d};
    F[static_cast<size_t>(f2)] = {d, b, c};
    removeFromVf(a, f2);
    removeFromVf(b, f1);
    vf[static_cast<size_t>(c)].push_back(f2);
    vf[static_cast<size_t>(d)].push_back(f1);
  }

  [[nodiscard]] TriMesh compact() const {
    std::vector<int> id(V.size(), -1);
    int nv = 0;
    for (size_t v = 0; v < V.size(); ++v)
      if (v_alive[v] && !vf[v].empty()) id[v] = nv++;
    int nf = 0;
    for (size_t f = 0; f < F.size(); ++f) nf += f_alive[f] ? 1 : 0;
    TriMesh m;
    m.V.resize(nv, 3);
    for (size_t v = 0; v < V.size(); ++v)
      if (id[v] >= 0) m.V.row(id[v]) = V[v].transpose();
    m.F.resize(nf, 3);
    int k = 0;
    for (size_t f = 0; f < F.size(); ++f)
      if (f_alive[f]) {
        for (int c = 0; c < 3; ++c) m.F(k, c) = id[static_cast<size_t>(F[f][c])];
        ++k;
      }
    return m;
  }
};

/// Smallest corner angle (rad) of triangle (p, q, r); 0 if degenerate.
double minAngle(const Vec3& p, const Vec3& q, const Vec3& r) {
  const Vec3 P[3] = {p, q, r};
  double best = std::numbers::pi;
  for (int c = 0; c < 3; ++c) {
    const Vec3 u = P[(c + 1) % 3] - P[c], w = P[(c + 2) % 3] - P[c];
    const double nu = u.norm(), nw = w.norm();
    if (nu <= 0 || nw <= 0) return 0;
    best = std::min(best, std::atan2(u.cross(w).norm(), u.dot(w)));
  }
  return best;
}

class Remesher {
 public:
  Remesher(DynMesh& m, const Projector& proj, const RemeshOptions& opt, RemeshReport& rep)
      : m_(m), proj_(proj), rep_(rep), L_(opt.target_edge_length_m) {
    cos_lim_ = std::cos(opt.max_normal_change_deg * std::numbers::pi / 180.0);
    min_area2_ = std::pow(1e-4 * L_ * L_, 2);
  }

  /// Puts vertices near the floor onto it (the marching mesh leaves them a fraction of a
  /// cell above), then projects the rim onto the crease.
  void snapToFloor(double tol) {
    if (!m_.has_floor) return;
    for (size_t v = 0; v < m_.V.size(); ++v)
      if (m_.V[v].z() - m_.floor < tol) m_.V[v].z() = m_.floor;
    for (size_t v = 0; v < m_.V.size(); ++v) {
      const int vi = static_cast<int>(v);
      if (m_.rank(vi) != kCrease) continue;
      const Vec3 p = proj_.project(m_.V[v], kCrease);
      if ((p - m_.V[v]).norm() < L_ && m_.ringOk(vi, p, 0.0, min_area2_)) m_.V[v] = p;
    }
  }

  void splitLong(double high) {
    for (auto [a, b] : m_.edges()) {
      int f1, f2;
      if (!m_.edgeFaces(a, b, f1, f2)) continue;
      if ((m_.V[a] - m_.V[b]).norm() <= high) continue;
      Rank r = kFree;
      if (m_.creaseEdge(f1, f2))
        r = kCrease;
      else if (m_.onPlane(a) && m_.onPlane(b) && m_.soleFace(f1))
        r = kPlane;
      const Vec3 mid = 0.5 * (m_.V[a] + m_.V[b]);
      const Vec3 p = proj_.project(mid, r);
      m_.split(a, b, f1, f2, mid);
      const int v = static_cast<int>(m_.V.size()) - 1;
      if ((p - mid).norm() < 0.5 * L_ && m_.ringOk(v, p, cos_lim_, min_area2_))
        m_.V[static_cast<size_t>(v)] = p;
      ++rep_.splits;
    }
  }

  /// May a be merged into b (classes, topology, geometry)?
  bool canCollapse(int a, int b, int f1, int f2, double high) const {
    const Rank ra = m_.rank(a), rb = m_.rank(b);
    if (ra == kPlane && rb == kFree) return false;
    if (ra == kCrease && (rb != kCrease || !m_.creaseEdge(f1, f2))) return false;
    const int c = m_.opposite(f1, a, b), d = m_.opposite(f2, a, b);
    if (c == d || m_.valence(c) <= 3 || m_.valence(d) <= 3) return false;
    if (m_.valence(a) + m_.valence(b) - 4 < 3) return false;
    // Link condition: a and b share exactly the neighbours c and d.
    const std::vector<int> na = m_.neighbours(a), nb = m_.neighbours(b);
    std::vector<int> common;
    std::set_intersection(na.begin(), na.end(), nb.begin(), nb.end(), std::back_inserter(common));
    if (common.size() != 2) return false;
    for (int u : na)
      if (u != b && (m_.V[static_cast<size_t>(u)] - m_.V[static_cast<size_t>(b)]).norm() > high)
        return false;
    return m_.ringOk(a, m_.V[static_cast<size_t>(b)], cos_lim_, min_area2_, f1, f2, b);
  }

  void collapseShort(double low, double high) {
    for (auto [a, b] : m_.edges()) {
      if (!m_.v_alive[static_cast<size_t>(a)] || !m_.v_alive[static_cast<size_t>(b)]) continue;
      int f1, f2;
      if (!m_.edgeFaces(a, b, f1, f2)) continue;
      if ((m_.V[a] - m_.V[b]).norm() >= low) continue;
      if (canCollapse(a, b, f1, f2, high)) {
        m_.collapse(a, b, f1, f2);
        ++rep_.collapses;
      } else if (canCollapse(b, a, f2, f1, high)) {
        m_.collapse(b, a, f2, f1);
        ++rep_.collapses;
      }
    }
  }

  /// Geometric and topological admissibility of flipping edge (a, b).
  bool canFlip(int a, int b, int f1, int f2, int& c, int& d) const {
    if (m_.creaseEdge(f1, f2)) return false;
    c = m_.opposite(f1, a, b);
    d = m_.opposite(f2, a, b);
    if (c == d || m_.valence(a) <= 3 || m_.valence(b) <= 3) return false;
    const std::vector<int> nc = m_.neighbours(c);
    if (std::binary_search(nc.begin(), nc.end(), d)) return false;
    const Vec3 n1 = m_.normal(f1), n2 = m_.normal(f2);
    if (n1.dot(n2) < cos_lim_ * n1.norm() * n2.norm()) return false;
    const Vec3 n3 = m_.normal(Face{c, a, d}), n4 = m_.normal(Face{d, b, c});
    if (n3.squaredNorm() < min_area2_ || n4.squaredNorm() < min_area2_) return false;
    const Vec3 navg = n1.normalized() + n2.normalized();
    for (const Vec3& n : {n3, n4})
      if (n.dot(navg) < cos_lim_ * n.norm() * navg.norm()) return false;
    return true;
  }

  void flipValence() {
    for (auto [a, b] : m_.edges()) {
      int f1, f2, c, d;
      if (!m_.edgeFaces(a, b, f1, f2) || !canFlip(a, b, f1, f2, c, d)) continue;
      auto dev = [&](int v, int delta) {
        const int e = m_.valence(v) + delta - 6;
        return e * e;
      };
      const int before = dev(a, 0) + dev(b, 0) + dev(c, 0) + dev(d, 0);
      const int after = dev(a, -1) + dev(b, -1) + dev(c, 1) + dev(d, 1);
      if (after < before) {
        m_.flip(a, b, f1, f2);
        ++rep_.flips;
      }
    }
  }

  int flipMinAngle() {
    int n = 0;
    for (auto [a, b] : m_.edges()) {
      int f1, f2, c, d;
      if (!m_.edgeFaces(a, b, f1, f2) || !canFlip(a, b, f1, f2, c, d)) continue;
      const auto& V = m_.V;
      const double before = std::min(minAngle(V[a], V[b], V[c]), minAngle(V[b], V[a], V[d]));
      const double after = std::min(minAngle(V[c], V[a], V[d]), minAngle(V[d], V[b], V[c]));
      if (after > before + 1e-4) {
        m_.flip(a, b, f1, f2);
        ++rep_.flips;
        ++n;
      }
    }
    return n;
  }

  void relax() {
    for (size_t vi = 0; vi < m_.V.size(); ++vi) {
      const int v = static_cast<int>(vi);
      if (!m_.v_alive[vi] || m_.vf[vi].empty()) continue;
      const Rank r = m_.rank(v);
      Vec3 target;
      if (r == kCrease) {
        // Along the rim: the midpoint of the two crease neighbours.
        std::vector<int> along;
        for (int u : m_.neighbours(v)) {
          int f1, f2;
          if (m_.edgeFaces(v, u, f1, f2) && m_.creaseEdge(f1, f2)) along.push_back(u);
        }
        if (along.size() != 2) continue;
        target = 0.5 * (m_.V[static_cast<size_t>(along[0])] + m_.V[static_cast<size_t>(along[1])]);
      } else {
        Vec3 c = Vec3::Zero(), n = Vec3::Zero();
        double area = 0;
        for (int f : m_.vf[vi]) {
          const Face& t = m_.F[static_cast<size_t>(f)];
          const Vec3 nf = m_.normal(f);
          const double af = nf.norm();
          c += af * (m_.V[t[0]] + m_.V[t[1]] + m_.V[t[2]]) / 3.0;
          n += nf;
          area += af;
        }
        if (area <= 0 || n.norm() <= 0) continue;
        c /= area;
        n.normalize();
        const Vec3 dlt = c - m_.V[vi];
        target = m_.V[vi] + dlt - dlt.dot(n) * n;
      }
      const Vec3 p = proj_.project(target, r);
      if ((p - m_.V[vi]).norm() > L_) continue;
      if (!m_.ringOk(v, p, 0.5, min_area2_)) continue;
      m_.V[vi] = p;
    }
  }

  int creaseCount() const {
    int n = 0;
    for (size_t v = 0; v < m_.V.size(); ++v)
      if (m_.v_alive[v] && !m_.vf[v].empty() && m_.rank(static_cast<int>(v)) == kCrease) ++n;
    return n;
  }

 private:
  DynMesh& m_;
  const Projector& proj_;
  RemeshReport& rep_;
  double L_;
  double cos_lim_ = 0.9;
  double min_area2_ = 0;
};

}  // namespace

TriQuality triangleQuality(const TriMesh& mesh) {
  TriQuality q;
  if (mesh.numFaces() == 0) return q;
  q.min_angle_deg = 180;
  q.max_angle_deg = 0;
  q.min_edge_m = std::numeric_limits<double>::infinity();
  double sum_min = 0, sum_edge = 0;
  const double deg = 180.0 / std::numbers::pi;
  for (int f = 0; f < mesh.numFaces(); ++f) {
    Vec3 P[3];
    for (int c = 0; c < 3; ++c) P[c] = mesh.V.row(mesh.F(f, c)).transpose();
    double fmin = 180, fmax = 0;
    for (int c = 0; c < 3; ++c) {
      const Vec3 u = P[(c + 1) % 3] - P[c], w = P[(c + 2) % 3] - P[c];
      const double a =
          (u.norm() > 0 && w.norm() > 0) ? std::atan2(u.cross(w).norm(), u.dot(w)) * deg : 0.0;
      fmin = std::min(fmin, a);
      fmax = std::max(fmax, a);
      const double e = u.norm();
      q.min_edge_m = std::min(q.min_edge_m, e);
      q.max_edge_m = std::max(q.max_edge_m, e);
      sum_edge += e;
    }
    q.min_angle_deg = std::min(q.min_angle_deg, fmin);
    q.max_angle_deg = std::max(q.max_angle_deg, fmax);
    sum_min += fmin;
    q.min_angle_histogram[static_cast<size_t>(std::clamp(static_cast<int>(fmin / 10.0), 0, 5))]++;
  }
  q.mean_min_angle_deg = sum_min / mesh.numFaces();
  q.mean_edge_m = sum_edge / (3.0 * mesh.numFaces());  // interior edges counted twice, evenly
  return q;
}

double edgeLengthForVertexCount(double area_m2, int vertices) {
  if (!(area_m2 > 0) || vertices <= 0)
    throwBadInput("edgeLengthForVertexCount: area_m2 and vertices must be > 0 (got " +
                  std::to_string(area_m2) + ", " + std::to_string(vertices) + ")");
  // A = F * sqrt(3)/4 L^2 with F = 2 V.
  return std::sqrt(2.0 * area_m2 / (std::sqrt(3.0) * vertices));
}

namespace {

TriMesh remeshOnce(const ImplicitShape& shape, const RemeshOptions& opt, RemeshReport& rep) {
  const double L = opt.target_edge_length_m;
  rep = RemeshReport{};
  rep.edge_length_m = L;
  ImplicitMeshOptions mo;
  mo.cell_size_m = opt.initial_cell_factor * L;
  mo.smoothing_rounds = 3;
  const TriMesh initial = meshImplicit(shape, mo);
  rep.initial_vertices = initial.numVertices();
  rep.initial_faces = initial.numFaces();

  const Projector proj(shape, L);
  DynMesh m(initial, proj.has_floor, proj.floor);
  Remesher r(m, proj, opt, rep);
  r.snapToFloor(0.05 * mo.cell_size_m);
  const double high = 4.0 / 3.0 * L, low = 4.0 / 5.0 * L;
  for (int it = 0; it < opt.iterations; ++it) {
    r.splitLong(high);
    r.collapseShort(low, high);
    r.flipValence();
    for (int k = 0; k < opt.relaxation_rounds; ++k) r.relax();
  }
  for (int k = 0; k < opt.final_flip_rounds; ++k) {
    if (r.flipMinAngle() == 0) break;
    r.relax();
  }
  rep.crease_vertices = r.creaseCount();
  TriMesh out = m.compact();
  const MeshReport check = checkMesh(out, 1e-4 * L * L * 1e-4);
  if (!check.watertight()) {
    std::string msg = "remeshImplicit: result is not watertight:";
    for (const auto& p : check.problems()) msg += " " + p + ";";
    throwInternal(msg);
  }
  rep.quality = triangleQuality(out);
  return out;
}

}  // namespace

TriMesh remeshImplicit(const ImplicitShape& shape, const RemeshOptions& opt, RemeshReport* report) {
  const double L = opt.target_edge_length_m;
  if (!(L > 0))
    throwBadInput("remeshImplicit: target_edge_length_m must be > 0 (got " + std::to_string(L) +
                  ")");
  if (!(opt.initial_cell_factor > 0))
    throwBadInput("remeshImplicit: initial_cell_factor must be > 0");
  if (opt.iterations < 0 || opt.relaxation_rounds < 0 || opt.final_flip_rounds < 0 ||
      opt.target_vertices < 0)
    throwBadInput(
        "remeshImplicit: iterations, relaxation_rounds, final_flip_rounds and target_vertices must "
        "be >= 0");
  if (!(opt.max_normal_change_deg > 0 && opt.max_normal_change_deg < 90))
    throwBadInput("remeshImplicit: max_normal_change_deg must be in (0, 90)");
  RemeshReport local;
  RemeshReport& rep = report ? *report : local;
  TriMesh out = remeshOnce(shape, opt, rep);
  if (opt.target_vertices > 0) {
    RemeshOptions second = opt;
    second.target_edge_length_m =
        L * std::sqrt(static_cast<double>(out.numVertices()) / opt.target_vertices);
    out = remeshOnce(shape, second, rep);
  }
  return out;
}

}  // namespace skinbot::mesh
