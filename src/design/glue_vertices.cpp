#include "design/glue_vertices.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.h"
#include "mesh/winding_number.h"

namespace skinbot::design {

double linkSegmentDistance(const SkeletonLink& link, const Vec3& p, double* t_out) {
  const Vec3 a = link.startW(), b = link.endW();
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  if (t_out) *t_out = t;
  return (p - (a + t * ab)).norm();
}

VecXi nearestLinkPerVertex(const MatX3& V, const RobotSpec& robot) {
  if (robot.links.empty())
    throwBadInput("nearestLinkPerVertex: robot '" + robot.name + "' has no links");
  VecXi out(V.rows());
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const Vec3 p = V.row(v).transpose();
    double best = std::numeric_limits<double>::infinity();
    int arg = 0;
    for (size_t l = 0; l < robot.links.size(); ++l) {
      const double d = linkSegmentDistance(robot.links[l], p);
      if (d < best) best = d, arg = static_cast<int>(l);
    }
    out[v] = arg;
  }
  return out;
}

namespace {

struct Candidate {
  int vertex;
  double t, d, score;
  int sector;
};

/// A unit vector perpendicular to d (world z projected off d, else world x).
Vec3 perpendicular(const Vec3& d) {
  Vec3 e = Vec3::UnitZ() - d.dot(Vec3::UnitZ()) * d;
  if (e.norm() < 0.1) e = Vec3::UnitX() - d.dot(Vec3::UnitX()) * d;
  return e.normalized();
}

}  // namespace

GlueVertices findGlueVertices(const SkinShell& shell, const RobotSpec& robot,
                              const GlueOptions& opt) {
  if (!(opt.band_start >= 0 && opt.band_start < opt.band_end && opt.band_end <= 1))
    throwBadInput("findGlueVertices: need 0 <= band_start < band_end <= 1 (got " +
                  std::to_string(opt.band_start) + ", " + std::to_string(opt.band_end) + ")");
  if (!(opt.radial_tolerance_m >= 0))
    throwBadInput("findGlueVertices: radial_tolerance_m must be >= 0");
  if (opt.count_per_link <= 0) throwBadInput("findGlueVertices: count_per_link must be > 0");
  const int nl = static_cast<int>(robot.links.size());
  std::vector<char> skinned(static_cast<size_t>(nl), 1);
  for (const std::string& name : opt.links_without_skin) {
    const int l = robot.linkIndex(name);
    if (l < 0)
      throwBadInput("findGlueVertices: links_without_skin names '" + name +
                    "', not a link of robot '" + robot.name + "'");
    skinned[static_cast<size_t>(l)] = 0;
  }
  const int n = shell.surface_vertices;
  const int first_inner = shell.innerVertex(0);
  const MatX3 inner = shell.tets.V.middleRows(first_inner, n);
  const VecXi nearest = nearestLinkPerVertex(inner, robot);

  std::vector<std::vector<Candidate>> cand(static_cast<size_t>(nl));
  for (int i = 0; i < n; ++i) {
    const int l = nearest[i];
    if (!skinned[static_cast<size_t>(l)]) continue;
    double t = 0;
    const double d =
        linkSegmentDistance(robot.links[static_cast<size_t>(l)], inner.row(i).transpose(), &t);
    const bool zero_length = robot.links[static_cast<size_t>(l)].length_m <= 0;
    if (!zero_length && (t < opt.band_start || t > opt.band_end)) continue;
    cand[static_cast<size_t>(l)].push_back({first_inner + i, t, d, 0, 0});
  }

  TriMesh hollow;  // the skin's inner surface (faces towards the skin; winding -1 inside)
  if (opt.allow_buried_links) {
    hollow.V = shell.tets.V;
    hollow.F = shell.inner_faces;
  }
  GlueVertices out;
  out.count_per_link.assign(static_cast<size_t>(nl), 0);
  out.ring_radius_m.assign(static_cast<size_t>(nl), 0.0);
  const double t_mid = 0.5 * (opt.band_start + opt.band_end);
  const int N = opt.count_per_link;
  for (int l = 0; l < nl; ++l) {
    if (!skinned[static_cast<size_t>(l)]) continue;
    const SkeletonLink& link = robot.links[static_cast<size_t>(l)];
    std::vector<Candidate>& c = cand[static_cast<size_t>(l)];
    if (c.empty() && opt.allow_buried_links) {
      // A link deep inside the hollow (a hip inside a large torso) has other links' skin all
      // around it: it carries none. Only a link outside the body is an error.
      const Vec3 mid = 0.5 * (link.startW() + link.endW());
      if (std::abs(mesh::windingNumber(hollow, mid)) > 0.5) {
        out.buried_links.push_back(l);
        continue;
      }
    }
    if (c.empty())
      throwBadInput(
          "findGlueVertices: link '" + link.name + "' of robot '" + robot.name +
          "' has no inner skin vertex around the middle of its segment (is the link outside the "
          "body? list it in links_without_skin if it carries no skin)");
    double ring = std::numeric_limits<double>::infinity();
    for (const Candidate& k : c) ring = std::min(ring, k.d);
    out.ring_radius_m[static_cast<size_t>(l)] = ring;
    const Vec3 dir = link.direction_W.normalized();
    const Vec3 e1 = perpendicular(dir), e2 = dir.cross(e1);
    const Vec3 a = link.startW();
    std::vector<Candidate> ring_c;
    for (Candidate k : c) {
      if (k.d > ring + opt.radial_tolerance_m) continue;
      const Vec3 r = shell.tets.V.row(k.vertex).transpose() - a;
      const double ang = std::atan2(r.dot(e2), r.dot(e1));  // (-pi, pi]
      k.sector = std::clamp(static_cast<int>((ang + std::numbers::pi) / (2 * std::numbers::pi) * N),
                            0, N - 1);
      k.score = std::abs(k.t - t_mid) * link.length_m + (k.d - ring);
      ring_c.push_back(k);
    }
    // Best by score, ties by vertex index (deterministic).
    std::sort(ring_c.begin(), ring_c.end(), [](const Candidate& x, const Candidate& y) {
      return x.score != y.score ? x.score < y.score : x.vertex < y.vertex;
    });
    std::vector<char> sector_used(static_cast<size_t>(N), 0), taken(ring_c.size(), 0);
    std::vector<Candidate> chosen;
    for (size_t k = 0; k < ring_c.size() && static_cast<int>(chosen.size()) < N; ++k)
      if (!sector_used[static_cast<size_t>(ring_c[k].sector)]) {
        sector_used[static_cast<size_t>(ring_c[k].sector)] = 1;
        taken[k] = 1;
        chosen.push_back(ring_c[k]);
      }
    for (size_t k = 0; k < ring_c.size() && static_cast<int>(chosen.size()) < N; ++k)
      if (!taken[k]) chosen.push_back(ring_c[k]);
    std::sort(chosen.begin(), chosen.end(),
              [](const Candidate& x, const Candidate& y) { return x.vertex < y.vertex; });
    for (const Candidate& k : chosen) {
      GlueVertex g;
      g.skin_vertex = k.vertex;
      g.link = l;
      g.p_LG = shell.tets.V.row(k.vertex).transpose() - link.p_WJ;
      g.distance_m = k.d;
      g.axial_fraction = k.t;
      out.vertices.push_back(g);
    }
    out.count_per_link[static_cast<size_t>(l)] = static_cast<int>(chosen.size());
  }
  return out;
}

}  // namespace skinbot::design
