#include "design/skin_shell.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.h"
#include "mesh/mesh_check.h"
#include "mesh/signed_volume.h"
#include "mesh/surface_smoothing.h"

namespace skinbot::design {
namespace {

using Tet = std::array<int, 4>;

/// Reference prism: bottom (0, 1, 2) counter-clockwise seen from the top (3, 4, 5), vertex
/// i + 3 above vertex i. Used only to fix the combinatorial orientation of split tets.
double canonicalVolume(const Tet& t) {
  static constexpr double P[6][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0},
                                     {0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
  auto v = [&](int i) { return Vec3(P[t[i]][0], P[t[i]][1], P[t[i]][2]); };
  return mesh::tetSignedVolume(v(0), v(1), v(2), v(3));
}

Tet oriented(Tet t) {
  if (canonicalVolume(t) < 0) std::swap(t[2], t[3]);
  return t;
}

/// Splits a prism (local layout as the reference prism) into three tets in local indices,
/// given the ranks r of its six vertices in a global vertex order (distinct). The
/// lowest-ranked vertex m is the apex of all three: tet (m, the triangle not holding m)
/// and the pyramid from m over the quad side not touching m, cut along that quad's
/// diagonal through its lowest-ranked vertex. The two quads touching m are cut through m,
/// their lowest-ranked vertex too, so every quad side follows one rule and the two prisms
/// on either side of it cut it the same way (a conforming split).
std::array<Tet, 3> splitPrism(const std::array<int, 6>& r) {
  const int m = static_cast<int>(std::min_element(r.begin(), r.end()) - r.begin());
  const int k = m % 3, i = (k + 1) % 3, j = (k + 2) % 3;
  const int quad_min = std::min({r[i], r[j], r[j + 3], r[i + 3]});
  std::array<Tet, 3> out;
  out[0] = oriented(m < 3 ? Tet{m, 3, 4, 5} : Tet{m, 0, 1, 2});
  if (quad_min == r[i] || quad_min == r[j + 3]) {  // diagonal i - (j + 3)
    out[1] = oriented({m, i, j, j + 3});
    out[2] = oriented({m, i, j + 3, i + 3});
  } else {  // diagonal j - (i + 3)
    out[1] = oriented({m, i, j, i + 3});
    out[2] = oriented({m, j, j + 3, i + 3});
  }
  return out;
}

/// The six interior dihedral angles (rad) of tet (p0..p3); 0 for a degenerate tet.
std::array<double, 6> dihedrals(const Vec3 p[4]) {
  Vec3 n[4];  // outward unit normal of the face opposite vertex k
  for (int k = 0; k < 4; ++k) {
    const Vec3& a = p[(k + 1) % 4];
    const Vec3& b = p[(k + 2) % 4];
    const Vec3& c = p[(k + 3) % 4];
    Vec3 nk = (b - a).cross(c - a);
    if (nk.dot(p[k] - a) > 0) nk = -nk;
    const double len = nk.norm();
    if (!(len > 0)) return {};
    n[k] = nk / len;
  }
  std::array<double, 6> out{};
  int q = 0;
  for (int k = 0; k < 4; ++k)
    for (int l = k + 1; l < 4; ++l)
      out[static_cast<size_t>(q++)] =
          std::numbers::pi - std::acos(std::clamp(n[k].dot(n[l]), -1.0, 1.0));
  return out;
}

void validate(const SkinSpec& skin, const SkinShellOptions& o) {
  auto bad = [](const std::string& what) { throwBadInput("buildSkinShell: " + what); };
  if (o.layers < 1 || o.layers > 2)
    bad("layers must be 1 or 2 (got " + std::to_string(o.layers) + ")");
  if (o.normal_smoothing_rounds < 0) bad("normal_smoothing_rounds must be >= 0");
  if (!(o.foot_blend_m >= 0)) bad("foot_blend_m must be >= 0");
  if (!(o.max_edge_scale >= 1)) bad("max_edge_scale must be >= 1");
  if (!(o.medial_fraction > 0 && o.medial_fraction < 1)) bad("medial_fraction must be in (0, 1)");
  if (!(o.min_inner_area_ratio > 0 && o.min_inner_area_ratio < 1))
    bad("min_inner_area_ratio must be in (0, 1)");
  if (!(o.fan_radius_factor > 0)) bad("fan_radius_factor must be > 0");
  if (o.max_fan_rounds < 0 || o.fan_iterations < 0)
    bad("max_fan_rounds and fan_iterations must be >= 0");
  if (!(o.max_normal_deviation_deg > 0 && o.max_normal_deviation_deg < 90))
    bad("max_normal_deviation_deg must be in (0, 90)");
  if (!(o.split_target_dihedral_deg >= 0 && o.split_target_dihedral_deg < 70))
    bad("split_target_dihedral_deg must be in [0, 70)");
  if (o.split_sweeps < 0) bad("split_sweeps must be >= 0");
  if (!(o.fix_shrink > 0 && o.fix_shrink < 1)) bad("fix_shrink must be in (0, 1)");
  if (o.max_fix_rounds < 0) bad("max_fix_rounds must be >= 0");
  if (!(o.min_volume_fraction > 0)) bad("min_volume_fraction must be > 0");
  if (!(skin.thickness_m > 0) || !(skin.foot_thickness_m > 0))
    bad("skin thickness_m and foot_thickness_m must be > 0 (got " +
        std::to_string(skin.thickness_m) + ", " + std::to_string(skin.foot_thickness_m) + ")");
}

/// Distance along the ray p - s d (0 < s <= s_max) to where f stops decreasing (its
/// decrease per step falls below 30% of the first step's: the medial axis of a thin part,
/// robust to rays that pass it slightly off-centre), or +inf within reach.
double medialDistance(const std::function<double(const Vec3&)>& field, const Vec3& p, const Vec3& d,
                      double s_max) {
  constexpr int kSamples = 32;
  const double ds = s_max / kSamples;
  double prev = field(p);
  double first = -1;
  for (int k = 1; k <= kSamples; ++k) {
    const double f = field(p - (k * ds) * d);
    const double drop = prev - f;
    if (first < 0) first = drop;
    if (drop <= 0 || drop < 0.3 * first) return (k - 1) * ds;
    prev = f;
  }
  return std::numeric_limits<double>::infinity();
}

/// Smallest cosine between an offset direction and the normals of its vertex's faces that
/// computeOffset accepts without tilting the direction (75 degrees).
constexpr double kMinVisibility = 0.26;

/// The stages of buildSkinShell on shared state (surface data, offset field, split order).
class ShellBuilder {
 public:
  ShellBuilder(const TriMesh& outer, const SkinBody& body, const SkinSpec& skin, double zone,
               const SkinShellOptions& opt)
      : outer_(outer),
        body_(body),
        opt_(opt),
        n_(outer.numVertices()),
        nf_(outer.numFaces()),
        L_(opt.layers) {
    fn_.resize(nf_, 3);
    farea_.resize(nf_);
    vn_ = MatX3::Zero(n_, 3);
    nbr_.resize(static_cast<size_t>(n_));
    vfaces_.resize(static_cast<size_t>(n_));
    for (int f = 0; f < nf_; ++f) {
      const Vec3 a = P(outer.F(f, 0)), b = P(outer.F(f, 1)), c = P(outer.F(f, 2));
      const Vec3 cr = (b - a).cross(c - a);
      farea_[f] = 0.5 * cr.norm();
      fn_.row(f) = cr.normalized().transpose();
      for (int k = 0; k < 3; ++k) {
        vn_.row(outer.F(f, k)) += cr.transpose();
        nbr_[static_cast<size_t>(outer.F(f, k))].push_back(outer.F(f, (k + 1) % 3));
        vfaces_[static_cast<size_t>(outer.F(f, k))].push_back(f);
      }
    }
    for (auto& l : nbr_) {
      std::sort(l.begin(), l.end());
      l.erase(std::unique(l.begin(), l.end()), l.end());
    }
    for (int v = 0; v < n_; ++v) vn_.row(v).normalize();
    raw_normal_ = vn_;
    // Face regions, then the nominal thickness: foot-zone rule, region and point overrides.
    face_region_ = VecXi::Zero(nf_);
    const int regions = static_cast<int>(body.region_names.size()) + 1;
    if (body.region_of)
      for (int f = 0; f < nf_; ++f) {
        const int r =
            body.region_of((P(outer.F(f, 0)) + P(outer.F(f, 1)) + P(outer.F(f, 2))) / 3.0);
        if (r < 0 || r >= regions)
          throwBadInput("buildSkinShell: region " + std::to_string(r) + " of outer face " +
                        std::to_string(f) + " is not in [0, " + std::to_string(regions) +
                        ") (region_names has " + std::to_string(regions - 1) + " names)");
        face_region_[f] = r;
      }
    nominal_.resize(n_);
    for (int v = 0; v < n_; ++v) {
      nominal_[v] = skinThicknessAt(outer.V(v, 2), skin, zone, opt.foot_blend_m);
      double region_t = std::numeric_limits<double>::infinity();
      for (int f : vfaces_[static_cast<size_t>(v)]) {
        const auto r = static_cast<size_t>(face_region_[f]);
        if (r < body.region_thickness_m.size() && body.region_thickness_m[r] > 0)
          region_t = std::min(region_t, body.region_thickness_m[r]);
      }
      if (std::isfinite(region_t)) nominal_[v] = region_t;
      if (body.thickness_m_at) {
        const double t = body.thickness_m_at(P(v));
        if (t > 0) nominal_[v] = t;
      }
    }
    if (!body.skip_medial_clamp.empty() && static_cast<int>(body.skip_medial_clamp.size()) != n_)
      throwBadInput("buildSkinShell: skip_medial_clamp has " +
                    std::to_string(body.skip_medial_clamp.size()) + " entries for " +
                    std::to_string(n_) + " outer vertices");
    scale_.resize(n_);
    depth_factor_.resize(n_);
    offset_.resize(n_);
    key_.resize(static_cast<size_t>(n_));
    thin_.assign(static_cast<size_t>(n_), 0);
    for (int v = 0; v < n_; ++v) key_[static_cast<size_t>(v)] = v;
    V_.resize(static_cast<Eigen::Index>(n_) * (L_ + 1), 3);
    cos_dev_ = std::cos(opt.max_normal_deviation_deg * std::numbers::pi / 180.0);
  }

  /// One Jacobi step of direction smoothing at `which` (all vertices if empty); a direction
  /// is only updated while it stays within max_normal_deviation_deg of the surface normal.
  void smoothDirections(const std::vector<int>& which) {
    MatX3 next = vn_;
    auto one = [&](int v) {
      Vec3 s = vn_.row(v).transpose();
      for (int u : nbr_[static_cast<size_t>(v)]) s += vn_.row(u).transpose();
      s.normalize();
      if (s.dot(raw_normal_.row(v)) >= cos_dev_) next.row(v) = s.transpose();
    };
    if (which.empty())
      for (int v = 0; v < n_; ++v) one(v);
    for (int v : which) one(v);
    vn_ = next;
  }

  /// Offset length of v: nominal thickness lengthened so the inner point lies that deep
  /// below every adjacent face plane, then clamped short of the medial axis.
  void computeOffset(int v) {
    // At a sharp tip the (smoothed) normal may not see every adjacent face; tilt it towards
    // the worst face until it does (prisms with d . n_face <= 0 invert at any thickness).
    std::vector<Vec3> normals;
    for (int f : vfaces_[static_cast<size_t>(v)]) normals.emplace_back(fn_.row(f).transpose());
    vn_.row(v) = mesh::visibleDirection(normals, vn_.row(v).transpose(), kMinVisibility).transpose();
    double min_dot = 1.0;
    for (int f : vfaces_[static_cast<size_t>(v)])
      min_dot = std::min(min_dot, vn_.row(v).dot(fn_.row(f)));
    scale_[v] = min_dot > 1.0 / opt_.max_edge_scale ? 1.0 / min_dot : opt_.max_edge_scale;
    depth_factor_[v] = std::max(min_dot, 0.0);
    const double s_max = nominal_[v] * scale_[v];
    const bool skip = !body_.field || (!body_.skip_medial_clamp.empty() &&
                                       body_.skip_medial_clamp[static_cast<size_t>(v)]);
    const double medial =
        skip ? std::numeric_limits<double>::infinity()
             : medialDistance(body_.field, P(v), vn_.row(v).transpose(), 2.0 * s_max);
    offset_[v] = std::min(s_max, opt_.medial_fraction * medial);
    thin_[static_cast<size_t>(v)] = opt_.medial_fraction * medial < s_max;
    // Where the field does not decrease inward at all (a sheet thinner than the sampling,
    // e.g. an ear or a horn tip of a scanned body) the skin there is nearly solid: a short
    // offset of 5 % of the nominal one; the inversion fix below shortens it further if needed.
    if (!(offset_[v] > 0)) {
      if (!std::isfinite(s_max) || !(s_max > 0))
        throwNumerical("buildSkinShell: no room for the skin under surface vertex " +
                       std::to_string(v) + " (the body field does not decrease inward there)");
      offset_[v] = 0.05 * s_max;
      thin_[static_cast<size_t>(v)] = true;
    }
  }
  void computeOffsets() {
    for (int v = 0; v < n_; ++v) computeOffset(v);
  }

  /// Positions of all layers from the current offsets.
  void place() {
    for (int k = 0; k <= L_; ++k)
      for (int v = 0; v < n_; ++v)
        V_.row(k * n_ + v) =
            outer_.V.row(v) - (static_cast<double>(k) / L_) * offset_[v] * vn_.row(v);
  }

  /// The tets of face f's prism in layer k, as global vertex ids, under the current order.
  [[nodiscard]] std::array<Tet, 3> prismTets(int f, int k) const {
    std::array<int, 6> g{}, r{};
    for (int c = 0; c < 3; ++c) {
      g[static_cast<size_t>(c)] = (k + 1) * n_ + outer_.F(f, c);  // bottom: deeper layer
      g[static_cast<size_t>(c + 3)] = k * n_ + outer_.F(f, c);    // top: towards the outside
    }
    // Global order: by layer, then key, then index; ranks local to this prism.
    auto less = [&](int a, int b) {
      const int la = a / n_, lb = b / n_;
      if (la != lb) return la < lb;
      const double ka = key_[static_cast<size_t>(a % n_)], kb = key_[static_cast<size_t>(b % n_)];
      return ka != kb ? ka < kb : a < b;
    };
    for (int x = 0; x < 6; ++x)
      for (int y = 0; y < 6; ++y)
        if (less(g[static_cast<size_t>(y)], g[static_cast<size_t>(x)])) ++r[static_cast<size_t>(x)];
    std::array<Tet, 3> t = splitPrism(r);
    for (Tet& tet : t)
      for (int& c : tet) c = g[static_cast<size_t>(c)];
    return t;
  }

  /// Volume at or below which a tet of face f's prism counts as flat: min_volume_fraction
  /// of a third of the prism's own volume (area x mean offset / layers).
  [[nodiscard]] double flatVolume(int f) const {
    const double s =
        (offset_[outer_.F(f, 0)] + offset_[outer_.F(f, 1)] + offset_[outer_.F(f, 2)]) / 3.0;
    return opt_.min_volume_fraction * farea_[f] * s / (3.0 * L_);
  }

  /// Smallest dihedral angle (rad; -1 if a tet is flat or inverted) of face f's prisms.
  [[nodiscard]] double prismQuality(int f) const {
    double worst = std::numbers::pi;
    for (int k = 0; k < L_; ++k)
      for (const Tet& t : prismTets(f, k)) {
        const Vec3 p[4] = {V_.row(t[0]).transpose(), V_.row(t[1]).transpose(),
                           V_.row(t[2]).transpose(), V_.row(t[3]).transpose()};
        if (mesh::tetSignedVolume(p[0], p[1], p[2], p[3]) <= flatVolume(f)) return -1;
        for (double a : dihedrals(p)) worst = std::min(worst, a);
      }
    return worst;
  }

  /// Faces (ascending) with a flat or inverted tet; `tets` gets their count.
  std::vector<int> flatFaces(int& tets) const {
    std::vector<int> faces;
    tets = 0;
    for (int f = 0; f < nf_; ++f) {
      int here = 0;
      for (int k = 0; k < L_; ++k)
        for (const Tet& t : prismTets(f, k))
          if (mesh::tetSignedVolume(V_.row(t[0]), V_.row(t[1]), V_.row(t[2]), V_.row(t[3])) <=
              flatVolume(f))
            ++here;
      if (here) faces.push_back(f), tets += here;
    }
    return faces;
  }

  /// Where offsets converge (sharp convex edges such as the sole rim), inner faces shrink
  /// or fold: smooth the directions around such faces until every inner face keeps
  /// min_inner_area_ratio of its outer area.
  void fan(SkinShellQuality& q) {
    std::vector<char> in_fan(static_cast<size_t>(n_), 0);
    for (int round = 0;; ++round) {
      place();
      std::vector<int> bad;
      for (int f = 0; f < nf_; ++f) {
        // In thin parts the inner surface is meant to be much smaller than the outer one.
        if (thin_[static_cast<size_t>(outer_.F(f, 0))] ||
            thin_[static_cast<size_t>(outer_.F(f, 1))] ||
            thin_[static_cast<size_t>(outer_.F(f, 2))])
          continue;
        const Vec3 a = V_.row(L_ * n_ + outer_.F(f, 0)), b = V_.row(L_ * n_ + outer_.F(f, 1)),
                   c = V_.row(L_ * n_ + outer_.F(f, 2));
        if (0.5 * (b - a).cross(c - a).dot(fn_.row(f).transpose()) / farea_[f] <
            opt_.min_inner_area_ratio)
          bad.push_back(f);
      }
      if (round == 0) q.compressed_faces_initial = static_cast<int>(bad.size());
      q.fan_rounds = round;
      if (bad.empty() || round == opt_.max_fan_rounds) return;
      // Multi-source search from the bad faces' vertices, within the radius of each source.
      std::vector<int> seed(static_cast<size_t>(n_), -1), queue;
      for (int f : bad)
        for (int c = 0; c < 3; ++c) {
          const int v = outer_.F(f, c);
          if (seed[static_cast<size_t>(v)] < 0)
            seed[static_cast<size_t>(v)] = v, queue.push_back(v);
        }
      for (size_t head = 0; head < queue.size(); ++head) {
        const int v = queue[head], s = seed[static_cast<size_t>(v)];
        const double radius = opt_.fan_radius_factor * nominal_[s];
        for (int u : nbr_[static_cast<size_t>(v)])
          if (seed[static_cast<size_t>(u)] < 0 && (P(u) - P(s)).norm() <= radius) {
            seed[static_cast<size_t>(u)] = s;
            queue.push_back(u);
          }
      }
      // Grow the fan region and relax the directions in it towards the harmonic field
      // between the (fixed) directions around it: the tilt then changes evenly across it.
      for (int v : queue) in_fan[static_cast<size_t>(v)] = 1;
      std::vector<int> region;
      for (int v = 0; v < n_; ++v)
        if (in_fan[static_cast<size_t>(v)]) region.push_back(v);
      for (int it = 0; it < opt_.fan_iterations; ++it) smoothDirections(region);
      for (int v : region) computeOffset(v);
    }
  }

  /// Local search over the vertex order that decides the prism splits: each vertex of a
  /// prism worse than split_target_dihedral_deg tries every slot among its neighbours'
  /// keys (only the order relative to neighbours matters) and keeps the one with the best
  /// worst dihedral angle over its prisms. Any order gives a conforming split.
  void optimizeSplit() {
    const double target = opt_.split_target_dihedral_deg * std::numbers::pi / 180.0;
    for (int sweep = 0; sweep < opt_.split_sweeps; ++sweep) {
      std::vector<char> mark(static_cast<size_t>(n_), 0);
      for (int f = 0; f < nf_; ++f)
        if (prismQuality(f) < target)
          for (int c = 0; c < 3; ++c) mark[static_cast<size_t>(outer_.F(f, c))] = 1;
      bool changed = false;
      for (int v = 0; v < n_; ++v) {
        if (!mark[static_cast<size_t>(v)]) continue;
        auto ringQuality = [&]() {
          double w = std::numbers::pi;
          for (int f : vfaces_[static_cast<size_t>(v)]) w = std::min(w, prismQuality(f));
          return w;
        };
        std::vector<double> ks;
        for (int u : nbr_[static_cast<size_t>(v)]) ks.push_back(key_[static_cast<size_t>(u)]);
        std::sort(ks.begin(), ks.end());
        std::vector<double> slots = {ks.front() - 1.0, ks.back() + 1.0};
        for (size_t i = 0; i + 1 < ks.size(); ++i)
          if (ks[i] < ks[i + 1]) slots.push_back(0.5 * (ks[i] + ks[i + 1]));
        const double original = key_[static_cast<size_t>(v)];
        double best_key = original, best = ringQuality();
        for (double s : slots) {
          key_[static_cast<size_t>(v)] = s;
          const double qv = ringQuality();
          if (qv > best + 1e-9) best = qv, best_key = s;
        }
        key_[static_cast<size_t>(v)] = best_key;
        changed = changed || best_key != original;
      }
      if (!changed) return;
    }
  }

  /// Remaining flat or inverted tets: shrink the offsets of their prisms (re-optimising the
  /// split each round). Throws if some remain after max_fix_rounds.
  void fixFlat(SkinShellQuality& q) {
    for (int round = 0;; ++round) {
      place();
      optimizeSplit();
      int tets = 0;
      const std::vector<int> bad = flatFaces(tets);
      if (round == 0) q.inverted_initial = tets;
      q.inverted_final = tets;
      q.fix_rounds = round;
      if (tets == 0) return;
      if (round == opt_.max_fix_rounds) {
        const int f = bad.front();
        const Vec3 c = (P(outer_.F(f, 0)) + P(outer_.F(f, 1)) + P(outer_.F(f, 2))) / 3.0;
        throwNumerical("buildSkinShell: " + std::to_string(tets) +
                       " flat or inverted tetrahedra remain after " + std::to_string(round) +
                       " offset-reduction rounds, e.g. under outer face " + std::to_string(f) +
                       " at (" + std::to_string(c.x()) + ", " + std::to_string(c.y()) + ", " +
                       std::to_string(c.z()) + ") m");
      }
      std::vector<char> shrink(static_cast<size_t>(n_), 0);
      for (int f : bad)
        for (int c = 0; c < 3; ++c) shrink[static_cast<size_t>(outer_.F(f, c))] = 1;
      for (int v = 0; v < n_; ++v)
        if (shrink[static_cast<size_t>(v)]) offset_[v] *= opt_.fix_shrink;
    }
  }

  /// Fills the shell from the final state.
  void finish(const SkinSpec& skin, SkinShell& out) const {
    out.surface_vertices = n_;
    out.layers = L_;
    out.outer_faces = outer_.F;
    out.tets.V = V_;
    out.tets.T.resize(static_cast<Eigen::Index>(nf_) * L_ * 3, 4);
    out.tet_outer_face.resize(out.tets.T.rows());
    for (int f = 0; f < nf_; ++f)
      for (int k = 0; k < L_; ++k) {
        const std::array<Tet, 3> t = prismTets(f, k);
        for (int q = 0; q < 3; ++q) {
          const Eigen::Index row = (static_cast<Eigen::Index>(f) * L_ + k) * 3 + q;
          for (int c = 0; c < 4; ++c)
            out.tets.T(row, c) = t[static_cast<size_t>(q)][static_cast<size_t>(c)];
          out.tet_outer_face[row] = f;
        }
      }
    out.inner_faces.resize(nf_, 3);
    for (int f = 0; f < nf_; ++f)
      out.inner_faces.row(f) << L_ * n_ + outer_.F(f, 0), L_ * n_ + outer_.F(f, 2),
          L_ * n_ + outer_.F(f, 1);

    SkinShellQuality& q = out.quality;
    out.vertex_layer.resize(V_.rows());
    out.thickness_m.resize(V_.rows());
    q.min_thickness_m = std::numeric_limits<double>::infinity();
    q.max_thickness_m = 0;
    q.clamped_vertices = 0;
    for (int v = 0; v < n_; ++v) {
      const double t = offset_[v] * depth_factor_[v];
      if (t < nominal_[v] * (1 - 1e-9)) ++q.clamped_vertices;
      q.min_thickness_m = std::min(q.min_thickness_m, t);
      q.max_thickness_m = std::max(q.max_thickness_m, t);
      for (int k = 0; k <= L_; ++k) {
        out.vertex_layer[k * n_ + v] = k;
        out.thickness_m[k * n_ + v] = t;
      }
    }

    // Regions of the outer faces (computed in the constructor).
    out.region_names = {"skin"};
    for (const std::string& r : body_.region_names) out.region_names.push_back(r);
    out.tet_region.resize(out.tets.T.rows());
    for (int f = 0; f < nf_; ++f)
      out.tet_region.segment(static_cast<Eigen::Index>(f) * L_ * 3, L_ * 3)
          .setConstant(face_region_[f]);
    q.tet_count_by_region.assign(out.region_names.size(), 0);
    for (Eigen::Index t = 0; t < out.tet_region.size(); ++t)
      q.tet_count_by_region[static_cast<size_t>(out.tet_region[t])]++;

    // Quality.
    q.min_dihedral_deg = 180;
    q.max_dihedral_deg = 0;
    q.min_volume_m3 = std::numeric_limits<double>::infinity();
    q.max_volume_m3 = 0;
    q.volume_m3 = 0;
    q.dihedral_histogram.fill(0);
    const double deg = 180.0 / std::numbers::pi;
    for (Eigen::Index t = 0; t < out.tets.T.rows(); ++t) {
      Vec3 p[4];
      for (int c = 0; c < 4; ++c) p[c] = V_.row(out.tets.T(t, c)).transpose();
      const double vol = mesh::tetSignedVolume(p[0], p[1], p[2], p[3]);
      q.min_volume_m3 = std::min(q.min_volume_m3, vol);
      q.max_volume_m3 = std::max(q.max_volume_m3, vol);
      q.volume_m3 += vol;
      for (double a : dihedrals(p)) {
        const double d = a * deg;
        q.min_dihedral_deg = std::min(q.min_dihedral_deg, d);
        q.max_dihedral_deg = std::max(q.max_dihedral_deg, d);
        q.dihedral_histogram[static_cast<size_t>(std::clamp(static_cast<int>(d / 10.0), 0, 17))]++;
      }
    }
    q.mean_volume_m3 = q.volume_m3 / static_cast<double>(out.tets.T.rows());
    q.mass_kg = q.volume_m3 * skin.density_kg_m3;
    if (!(q.min_volume_m3 > 0))  // fixFlat guarantees this; a broken invariant otherwise
      throwInternal("buildSkinShell: a tet of volume " + std::to_string(q.min_volume_m3) +
                    " m^3 survived the offset fix");
  }

 private:
  [[nodiscard]] Vec3 P(int v) const { return outer_.V.row(v).transpose(); }

  const TriMesh& outer_;
  const SkinBody& body_;
  const SkinShellOptions& opt_;
  int n_, nf_, L_;
  MatX3 fn_, vn_, raw_normal_;
  VecX farea_, nominal_, scale_, depth_factor_, offset_;
  VecXi face_region_;
  std::vector<std::vector<int>> nbr_, vfaces_;
  std::vector<double> key_;  ///< per outer vertex: the split order key
  std::vector<char> thin_;   ///< per outer vertex: offset clamped at the medial axis
  MatX3 V_;
  double cos_dev_ = 0.5;
};

}  // namespace

double skinThicknessAt(double z, const SkinSpec& skin, double zone, double blend) {
  if (blend <= 0) return z < zone ? skin.foot_thickness_m : skin.thickness_m;
  const double x = std::clamp((z - (zone - 0.5 * blend)) / blend, 0.0, 1.0);
  const double s = x * x * (3 - 2 * x);
  return skin.foot_thickness_m + s * (skin.thickness_m - skin.foot_thickness_m);
}

SkinBody skinBodyFromShape(const mesh::ImplicitShape& shape, const SkinSpec& skin) {
  SkinBody body;
  body.field = [shape](const Vec3& p) { return shape.eval(p); };
  for (const SoftRegion& r : skin.soft_regions) body.region_names.push_back(r.name);
  std::vector<int> prim_region(shape.primitives.size(), 0);
  for (size_t p = 0; p < shape.primitives.size(); ++p)
    for (size_t r = 0; r < skin.soft_regions.size() && prim_region[p] == 0; ++r)
      for (const std::string& name : skin.soft_regions[r].primitives)
        if (name == shape.primitives[p].name) prim_region[p] = static_cast<int>(r) + 1;
  if (!shape.primitives.empty())
    body.region_of = [prims = shape.primitives, prim_region](const Vec3& c) {
      size_t best = 0;
      double best_f = std::numeric_limits<double>::infinity();
      for (size_t p = 0; p < prims.size(); ++p) {
        const double e = prims[p].eval(c);
        if (e < best_f) best_f = e, best = p;
      }
      return prim_region[best];
    };
  return body;
}

SkinShell buildSkinShell(const TriMesh& outer, const mesh::ImplicitShape& shape,
                         const SkinSpec& skin, double foot_zone_height_m,
                         const SkinShellOptions& opt) {
  return buildSkinShell(outer, skinBodyFromShape(shape, skin), skin, foot_zone_height_m, opt);
}

SkinShell buildSkinShell(const TriMesh& outer, const SkinBody& body, const SkinSpec& skin,
                         double foot_zone_height_m, const SkinShellOptions& opt) {
  validate(skin, opt);
  const mesh::MeshReport chk = mesh::checkMesh(outer);
  if (!chk.watertight() || chk.unreferenced_vertices > 0) {
    std::string msg = "buildSkinShell: the outer surface must be closed, manifold and outward:";
    for (const auto& p : chk.problems()) msg += " " + p + ";";
    if (chk.unreferenced_vertices > 0) msg += " unreferenced vertices;";
    throwBadInput(msg);
  }
  SkinShell out;
  ShellBuilder b(outer, body, skin, foot_zone_height_m, opt);
  for (int round = 0; round < opt.normal_smoothing_rounds; ++round) b.smoothDirections({});
  b.computeOffsets();
  b.fan(out.quality);
  b.fixFlat(out.quality);
  b.finish(skin, out);
  return out;
}

}  // namespace skinbot::design
