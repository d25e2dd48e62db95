#include "physics/coupling/skin_collision.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "physics/contact/distance_penalty.h"
#include "physics/multibody/link_jacobian.h"

namespace skinbot::physics::coupling {
namespace ct = physics::contact;

SkinCollisionData makeSkinCollisionData(const SkinCollisionSettings& s, const multibody::Model& sk,
                                        int nv, const std::vector<char>& glue_vertex) {
  SkinCollisionData d;
  for (size_t i = 0; i < s.capsules.size(); ++i) {
    const CapsuleCollider& c = s.capsules[i];
    const std::string where = "skin collision: capsule " + std::to_string(i);
    if (c.link < 0 || c.link >= sk.numLinks())
      throwBadInput(where + ": link " + std::to_string(c.link) + " out of range [0, " +
                    std::to_string(sk.numLinks()) + ")");
    if (!(c.radius_m > 0)) throwBadInput(where + ": radius_m must be > 0");
    if (!((c.p1_L - c.p0_L).norm() > 1e-9))
      throwBadInput(where + ": the segment's end points coincide (use distinct p0_L, p1_L)");
  }
  if (!s.capsules.empty()) {
    if (s.capsule_margin_m < 0) throwBadInput("skin collision: capsule_margin_m must be >= 0");
    if (!(s.capsule_stiffness_n_per_m > 0))
      throwBadInput("skin collision: capsule_stiffness_n_per_m must be > 0");
    std::vector<int> cand = s.capsule_vertices;
    if (cand.empty())
      for (int v = 0; v < nv; ++v) cand.push_back(v);
    for (int v : cand) {
      if (v < 0 || v >= nv)
        throwBadInput("skin collision: capsule vertex " + std::to_string(v) + " out of range");
      if (!glue_vertex[static_cast<size_t>(v)]) d.capsule_vertices.push_back(v);
    }
    std::sort(d.capsule_vertices.begin(), d.capsule_vertices.end());
    d.capsule_vertices.erase(std::unique(d.capsule_vertices.begin(), d.capsule_vertices.end()),
                             d.capsule_vertices.end());
  }
  if (s.self_collision) {
    if (!(s.self_dhat_m > 0)) throwBadInput("skin collision: self_dhat_m must be > 0");
    if (!(s.self_stiffness_n_per_m > 0))
      throwBadInput("skin collision: self_stiffness_n_per_m must be > 0");
    if (s.self_exclude_rings < 1) throwBadInput("skin collision: self_exclude_rings must be >= 1");
    if (s.self_broad_margin_m < 0)
      throwBadInput("skin collision: self_broad_margin_m must be >= 0");
    if (s.self_faces.rows() == 0)
      throwBadInput("skin collision: self_collision needs self_faces (the outer surface)");
    std::vector<std::vector<int>> adj(static_cast<size_t>(nv));
    for (int f = 0; f < s.self_faces.rows(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int a = s.self_faces(f, k), b = s.self_faces(f, (k + 1) % 3);
        if (a < 0 || a >= nv)
          throwBadInput("skin collision: self_faces row " + std::to_string(f) + " has vertex " +
                        std::to_string(a) + " out of range");
        adj[static_cast<size_t>(a)].push_back(b);
        adj[static_cast<size_t>(b)].push_back(a);
        d.self_vertices.push_back(a);
      }
    std::sort(d.self_vertices.begin(), d.self_vertices.end());
    d.self_vertices.erase(std::unique(d.self_vertices.begin(), d.self_vertices.end()),
                          d.self_vertices.end());
    // Ring neighbourhoods by breadth-first search on the surface's edge graph.
    d.near.assign(static_cast<size_t>(nv), {});
    std::vector<int> mark(static_cast<size_t>(nv), -1);
    for (int v : d.self_vertices) {
      std::vector<int> ring = {v}, frontier = {v};
      mark[static_cast<size_t>(v)] = v;
      for (int r = 0; r < s.self_exclude_rings; ++r) {
        std::vector<int> next;
        for (int u : frontier)
          for (int w : adj[static_cast<size_t>(u)])
            if (mark[static_cast<size_t>(w)] != v) {
              mark[static_cast<size_t>(w)] = v;
              next.push_back(w);
              ring.push_back(w);
            }
        frontier.swap(next);
      }
      std::sort(ring.begin(), ring.end());
      d.near[static_cast<size_t>(v)] = std::move(ring);
    }
  }
  return d;
}

namespace {

int64_t cellKey(int64_t i, int64_t j, int64_t k) {
  const int64_t off = 1 << 20;
  return ((i + off) << 42) | ((j + off) << 21) | (k + off);
}

Vec3 pos(const Eigen::Ref<const VecX>& x, int v) { return x.segment<3>(3 * v); }

/// Adds blk (d2E / dx_vi dx_vj) to the lower triangle of H; the entries must exist.
void addLower(Eigen::SparseMatrix<double>& H, int row_dof, int col_dof, double value) {
  if (row_dof < col_dof) std::swap(row_dof, col_dof);
  const int* begin = H.innerIndexPtr() + H.outerIndexPtr()[col_dof];
  const int* end = H.innerIndexPtr() + H.outerIndexPtr()[col_dof + 1];
  const int* it = std::lower_bound(begin, end, row_dof);
  if (it == end || *it != row_dof)
    throwInternal("skin collision: Hessian entry (" + std::to_string(row_dof) + ", " +
                  std::to_string(col_dof) + ") is not in the pattern");
  H.valuePtr()[it - H.innerIndexPtr()] += value;
}

}  // namespace

void updateSelfCollisionCandidates(const SkinCollisionSettings& s, SkinCollisionData& d,
                                   const Eigen::Ref<const VecX>& x0,
                                   const Eigen::Ref<const VecX>& x1) {
  if (!s.self_collision) return;
  const MatX3i& F = s.self_faces;
  const double reach = s.self_dhat_m + s.self_broad_margin_m;
  double edge = 0;
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) edge += (pos(x0, F(f, k)) - pos(x0, F(f, (k + 1) % 3))).norm();
  const double h = std::max(edge / (3.0 * static_cast<double>(F.rows())), reach);
  auto cellOf = [&](double c) { return static_cast<int64_t>(std::floor(c / h)); };
  std::vector<std::pair<int64_t, int>> cells;
  for (int f = 0; f < F.rows(); ++f) {
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (int k = 0; k < 3; ++k) {
      lo = lo.cwiseMin(pos(x0, F(f, k))).cwiseMin(pos(x1, F(f, k)));
      hi = hi.cwiseMax(pos(x0, F(f, k))).cwiseMax(pos(x1, F(f, k)));
    }
    lo.array() -= reach, hi.array() += reach;
    for (int64_t i = cellOf(lo.x()); i <= cellOf(hi.x()); ++i)
      for (int64_t j = cellOf(lo.y()); j <= cellOf(hi.y()); ++j)
        for (int64_t k = cellOf(lo.z()); k <= cellOf(hi.z()); ++k)
          cells.emplace_back(cellKey(i, j, k), f);
  }
  std::sort(cells.begin(), cells.end());
  std::vector<Eigen::Vector2i> pairs;
  std::vector<int> faces;
  for (int v : d.self_vertices) {
    faces.clear();
    const Vec3 a = pos(x0, v), b = pos(x1, v);
    const Vec3 lo = a.cwiseMin(b), hi = a.cwiseMax(b);
    for (int64_t i = cellOf(lo.x()); i <= cellOf(hi.x()); ++i)
      for (int64_t j = cellOf(lo.y()); j <= cellOf(hi.y()); ++j)
        for (int64_t k = cellOf(lo.z()); k <= cellOf(hi.z()); ++k) {
          const int64_t key = cellKey(i, j, k);
          auto it = std::lower_bound(cells.begin(), cells.end(), std::make_pair(key, -1));
          for (; it != cells.end() && it->first == key; ++it) faces.push_back(it->second);
        }
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    const std::vector<int>& nr = d.near[static_cast<size_t>(v)];
    for (int f : faces) {
      bool excluded = false;
      for (int k = 0; k < 3; ++k)
        excluded = excluded || std::binary_search(nr.begin(), nr.end(), F(f, k));
      if (excluded) continue;
      const double d0 = ct::pointTriangleDistance2(a, pos(x0, F(f, 0)), pos(x0, F(f, 1)),
                                                   pos(x0, F(f, 2)), nullptr);
      const double d1 = ct::pointTriangleDistance2(b, pos(x1, F(f, 0)), pos(x1, F(f, 1)),
                                                   pos(x1, F(f, 2)), nullptr);
      if (std::min(d0, d1) < reach * reach) pairs.emplace_back(v, f);
    }
  }
  const bool same = pairs.size() == d.self_pairs.size() &&
                    std::equal(pairs.begin(), pairs.end(), d.self_pairs.begin());
  if (same && d.self_pattern.rows() == x0.size()) {
    d.pattern_changed = false;
    return;
  }
  d.self_pairs = std::move(pairs);
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(d.self_pairs.size() * 78);
  for (const auto& p : d.self_pairs) {
    const std::array<int, 4> vert = {p[0], F(p[1], 0), F(p[1], 1), F(p[1], 2)};
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j) {
        const int ri = 3 * vert[static_cast<size_t>(i / 3)] + i % 3;
        const int cj = 3 * vert[static_cast<size_t>(j / 3)] + j % 3;
        if (ri >= cj) trip.emplace_back(ri, cj, 0.0);
      }
  }
  d.self_pattern.resize(x0.size(), x0.size());
  d.self_pattern.setFromTriplets(trip.begin(), trip.end());
  d.self_pattern.makeCompressed();
  d.pattern_changed = true;
}

double skinCollisionPenalty(const SkinCollisionSettings& s, const multibody::Model& sk,
                            const multibody::Data& mb, const SkinCollisionData& d,
                            const Eigen::Ref<const VecX>& x, const CollisionDerivatives& out,
                            CollisionStats* stats) {
  CollisionStats st;
  double energy = 0;
  const int nv = sk.nv();
  const bool want_h = out.H_xx || out.H_xw || out.H_ww;
  const bool want_g = out.grad_x || out.grad_w || want_h;
  ct::Vec9 g9;
  ct::Mat9 H9;
  MatX J6(6, nv), Jab(6, nv);
  // ---- capsules ----
  for (const CapsuleCollider& c : s.capsules) {
    const Vec3 a = mb.p_WL[c.link] + mb.R_WL[c.link] * c.p0_L;
    const Vec3 b = mb.p_WL[c.link] + mb.R_WL[c.link] * c.p1_L;
    const double reach = c.radius_m + s.capsule_margin_m;
    bool have_jacobian = false;
    for (int v : d.capsule_vertices) {
      const Vec3 p = pos(x, v);
      const double d2 = ct::pointSegmentDistance2(p, a, b, nullptr);
      if (d2 >= reach * reach) continue;
      const double e =
          ct::pointSegmentPenalty(p, a, b, reach, s.capsule_stiffness_n_per_m,
                                  want_g ? &g9 : nullptr, want_h ? &H9 : nullptr, true);
      if (e <= 0) continue;
      energy += e;
      ++st.capsule_active;
      st.capsule_depth_max_m = std::max(st.capsule_depth_max_m, c.radius_m - std::sqrt(d2));
      if (!want_g) continue;
      if (!have_jacobian && (out.grad_w || out.H_xw || out.H_ww)) {
        multibody::linkJacobian(sk, mb, c.link, c.p0_L, J6);
        Jab.topRows<3>() = J6.topRows<3>();
        multibody::linkJacobian(sk, mb, c.link, c.p1_L, J6);
        Jab.bottomRows<3>() = J6.topRows<3>();
        have_jacobian = true;
      }
      if (out.grad_x) out.grad_x->segment<3>(3 * v) += g9.head<3>();
      if (out.grad_w) *out.grad_w += Jab.transpose() * g9.tail<6>();
      if (out.H_xx)
        for (int r = 0; r < 3; ++r)
          for (int k = 0; k <= r; ++k) addLower(*out.H_xx, 3 * v + r, 3 * v + k, H9(r, k));
      if (out.H_xw) out.H_xw->middleRows<3>(3 * v) += H9.topRightCorner<3, 6>() * Jab;
      if (out.H_ww) *out.H_ww += Jab.transpose() * H9.bottomRightCorner<6, 6>() * Jab;
    }
  }
  st.capsule_depth_max_m = std::max(st.capsule_depth_max_m, 0.0);
  // ---- self-collision ----
  if (s.self_collision) {
    ct::Vec12P g12;
    ct::Mat12P H12;
    double gap_min = 1e300;
    for (const auto& p : d.self_pairs) {
      const std::array<int, 4> vert = {p[0], s.self_faces(p[1], 0), s.self_faces(p[1], 1),
                                       s.self_faces(p[1], 2)};
      const double e = ct::pointTrianglePenalty(
          pos(x, vert[0]), pos(x, vert[1]), pos(x, vert[2]), pos(x, vert[3]), s.self_dhat_m,
          s.self_stiffness_n_per_m, want_g ? &g12 : nullptr, want_h ? &H12 : nullptr, true);
      if (e <= 0) continue;
      energy += e;
      ++st.self_active;
      gap_min = std::min(gap_min, s.self_dhat_m - std::sqrt(2.0 * e / s.self_stiffness_n_per_m));
      if (out.grad_x)
        for (int i = 0; i < 4; ++i)
          out.grad_x->segment<3>(3 * vert[static_cast<size_t>(i)]) += g12.segment<3>(3 * i);
      if (out.H_xx)
        for (int i = 0; i < 12; ++i)
          for (int j = 0; j < 12; ++j) {
            const int ri = 3 * vert[static_cast<size_t>(i / 3)] + i % 3;
            const int cj = 3 * vert[static_cast<size_t>(j / 3)] + j % 3;
            if (ri >= cj) addLower(*out.H_xx, ri, cj, H12(i, j));
          }
    }
    st.self_gap_min_m = st.self_active ? gap_min : 0.0;
  }
  if (stats) *stats = st;
  return energy;
}

}  // namespace skinbot::physics::coupling
