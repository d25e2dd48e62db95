#include "design/template_embedding.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "core/error.h"
#include "mesh/surface_distance.h"

namespace skinbot::design {
namespace {

Vec3 mirror(const Vec3& p) { return Vec3(p.x(), -p.y(), p.z()); }

/// Distance from an inside point p along unit u to the surface, by sphere tracing on the
/// unsigned distance (each step is the empty ball's radius, so it never overshoots).
double trace(const mesh::SurfaceDistance& d, const Vec3& p, const Vec3& u) {
  double t = 0;
  for (int it = 0; it < 400; ++it) {
    const double s = d.distance(p + t * u);
    if (s < 1e-5) break;
    t += s;
  }
  return t;
}

/// Smallest distance to the surface across the link axis at p: rays in 8 directions
/// perpendicular to the unit direction d.
double lateralRadius(const mesh::SurfaceDistance& dist, const Vec3& p, const Vec3& d) {
  if (!dist.inside(p)) return 0;
  const Vec3 helper = std::abs(d.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
  const Vec3 e1 = d.cross(helper).normalized(), e2 = d.cross(e1);
  double r = std::numeric_limits<double>::max();
  for (int k = 0; k < 8; ++k) {
    const double a = k * std::numbers::pi / 4;
    r = std::min(r, trace(dist, p, std::cos(a) * e1 + std::sin(a) * e2));
  }
  return r;
}

/// Point at arc length s along a polyline (clamped).
Vec3 along(const std::vector<Vec3>& P, double s) {
  for (size_t i = 1; i < P.size(); ++i) {
    const double l = (P[i] - P[i - 1]).norm();
    if (s <= l || i + 1 == P.size())
      return P[i - 1] + (l > 0 ? std::min(s / l, 1.0) : 0.0) * (P[i] - P[i - 1]);
    s -= l;
  }
  return P.back();
}

double polylineLength(const std::vector<Vec3>& P) {
  double l = 0;
  for (size_t i = 1; i < P.size(); ++i) l += (P[i] - P[i - 1]).norm();
  return l;
}

/// Torso axis height at x (linear along the polyline; nearest end beyond it).
double axisHeightAt(const SkeletalBranch& axis, double x) {
  double best = axis.points(0, 2), best_dx = std::numeric_limits<double>::max();
  for (int i = 0; i < axis.size(); ++i) {
    if (i > 0) {
      const double x0 = axis.points(i - 1, 0), x1 = axis.points(i, 0);
      if ((x0 - x) * (x1 - x) <= 0 && x0 != x1) {
        const double t = (x - x0) / (x1 - x0);
        return (1 - t) * axis.points(i - 1, 2) + t * axis.points(i, 2);
      }
    }
    const double dx = std::abs(axis.points(i, 0) - x);
    if (dx < best_dx) best_dx = dx, best = axis.points(i, 2);
  }
  return best;
}

std::string fmtMm(double m) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f mm", 1e3 * m);
  return b;
}

}  // namespace

EmbeddedSkeleton embedTemplate(const SkeletonTemplate& tpl, const TriMesh& body,
                               const SkeletalLine& line, const EmbeddingOptions& opt) {
  const auto t_start = std::chrono::steady_clock::now();
  if (tpl.leg.empty()) throwBadInput("embedTemplate: template '" + tpl.name + "' has no leg links");
  if (opt.foot_thickness_m <= 0 || opt.skin_thickness_m < 0 || opt.clearance_m < 0 ||
      opt.min_width_m <= 0 || opt.default_max_width_m <= opt.min_width_m)
    throwBadInput(
        "embedTemplate: thicknesses, clearance and widths must be positive "
        "(default_max_width_m > min_width_m)");
  if (!opt.max_leg_link_widths_m.empty() && opt.max_leg_link_widths_m.size() != tpl.leg.size())
    throwBadInput("embedTemplate: max_leg_link_widths_m needs one width per template leg link (" +
                  std::to_string(tpl.leg.size()) + ")");
  const mesh::SurfaceDistance dist(body);
  const double margin = opt.skin_thickness_m + opt.clearance_m;
  EmbeddedSkeleton out;

  // ---- torso centre: midway between front and rear feet, on the torso axis ----
  auto tip = [&](int q) -> Vec3 {
    const SkeletalBranch& b = line.limbs[static_cast<size_t>(q)];
    return b.points.row(b.size() - 1).transpose();
  };
  const double cx = 0.25 * (tip(0).x() + tip(1).x() + tip(2).x() + tip(3).x());
  const Vec3 c(cx, 0.0, axisHeightAt(line.torso, cx));
  if (!dist.inside(c))
    throwBadInput("embedTemplate: the torso centre " + fmtMm(c.x()) + ", " + fmtMm(c.z()) +
                  " (x, z) on the skeletal line lies outside the body");
  out.p_WTorso = c;

  // ---- torso box: fractions of the inside extent, then shrunk until inside ----
  double b = opt.torso_width_fraction *
             std::min(trace(dist, c, Vec3::UnitY()), trace(dist, c, -Vec3::UnitY()));
  double h = opt.torso_height_fraction *
             std::min(trace(dist, c, Vec3::UnitZ()), trace(dist, c, -Vec3::UnitZ()));

  // Where each limb leaves the (x-unbounded) torso box; legs run from there.
  struct LegPath {
    Vec3 exit_W;
    std::vector<Vec3> rest_W;  // polyline points beyond the exit, then the foot point
  };
  auto legPath = [&](int q) {
    const SkeletalBranch& br = line.limbs[static_cast<size_t>(q)];
    auto outside = [&](const Vec3& p) {
      return std::abs(p.y() - c.y()) > b || std::abs(p.z() - c.z()) > h;
    };
    LegPath lp;
    int k = 1;
    while (k < br.size() && !outside(br.points.row(k).transpose())) ++k;
    if (k == br.size()) k = br.size() - 1;
    const Vec3 a = br.points.row(k - 1).transpose(), e = br.points.row(k).transpose();
    // Bisect the crossing on the segment.
    double lo = 0, hi = 1;
    for (int it = 0; it < 30; ++it) {
      const double m = 0.5 * (lo + hi);
      (outside(a + m * (e - a)) ? hi : lo) = m;
    }
    lp.exit_W = a + hi * (e - a);
    for (int i = k; i < br.size(); ++i) lp.rest_W.push_back(br.points.row(i).transpose());
    const Vec3 t = br.points.row(br.size() - 1).transpose();
    lp.rest_W.emplace_back(t.x(), t.y(), opt.foot_thickness_m);
    return lp;
  };
  std::array<LegPath, 4> paths;
  for (int q = 0; q < 4; ++q) paths[static_cast<size_t>(q)] = legPath(q);

  auto hipOf = [&](int q) -> Vec3 {
    const bool front = q < 2, right = q % 2 == 1;
    const auto& ov = front ? opt.front_left_hip_W : opt.rear_left_hip_W;
    if (ov) return right ? mirror(*ov) : *ov;
    const Vec3& e = paths[static_cast<size_t>(q)].exit_W;
    // At most the torso's half-width out, at least a quarter of it (hips apart).
    const double y = std::clamp(std::abs(e.y() - c.y()), 0.25 * b, b);
    return Vec3(e.x(), c.y() + (right ? -y : y), c.z());
  };
  double hip_span = 0;
  for (int q = 0; q < 4; ++q) hip_span = std::max(hip_span, std::abs(hipOf(q).x() - c.x()));
  double max_w = opt.default_max_width_m;
  for (double w : opt.max_leg_link_widths_m) max_w = std::max(max_w, w);
  double a = hip_span + max_w;
  for (int it = 0; it < 200; ++it) {
    bool fail_end = false, fail_side = false;
    for (int i = 0; i <= 6; ++i)
      for (int j = 0; j <= 4; ++j)
        for (int k = 0; k <= 4; ++k) {
          if (i % 6 && j % 4 && k % 4) continue;  // surface samples only
          const Vec3 p = c + Vec3(a * (i / 3.0 - 1), b * (j / 2.0 - 1), h * (k / 2.0 - 1));
          if (dist.depth(p) >= margin) continue;
          (i % 6 == 0 && a > hip_span ? fail_end : fail_side) = true;
        }
    if (!fail_end && !fail_side) break;
    if (fail_end) a = std::max(hip_span, 0.97 * a);
    if (fail_side) b *= 0.97, h *= 0.97;
  }
  out.torso_size_m = Vec3(2 * a, 2 * b, 2 * h);

  // ---- legs: joints along the limb paths by the template's relative lengths ----
  const size_t nl = tpl.leg.size();
  double rel_sum = 0;
  for (const auto& l : tpl.leg) rel_sum += l.relative_length;
  auto joints = [&](int q) {
    std::vector<Vec3> P{hipOf(q)};
    const LegPath& lp = paths[static_cast<size_t>(q)];
    // The polyline beyond the exit, from the hip on (skip points the hip already passed).
    for (const Vec3& p : lp.rest_W) P.push_back(p);
    const double S = polylineLength(P);
    std::vector<Vec3> J{P.front()};
    double s = 0;
    for (size_t k = 0; k < nl; ++k) {
      s += tpl.leg[k].relative_length / rel_sum * S;
      J.push_back(k + 1 == nl ? P.back() : along(P, s));
    }
    for (Vec3& j : J) {
      j -= c;
      if (q % 2 == 1) j = mirror(j);
    }
    return J;
  };
  auto embedLeg = [&](int left, const char* which) {
    const std::vector<Vec3> JL = joints(left), JR = joints(left + 1);
    std::vector<Vec3> J(JL.size());
    for (size_t k = 0; k < J.size(); ++k) J[k] = 0.5 * (JL[k] + JR[k]);
    EmbeddedLeg leg;
    leg.hip_m = J[0];
    for (size_t k = 0; k < nl; ++k) {
      const Vec3 seg = J[k + 1] - J[k];
      const double len = std::max(seg.norm(), 0.005);
      const Vec3 d = seg.norm() > 1e-9 ? Vec3(seg / seg.norm()) : tpl.leg[k].direction;
      leg.lengths_m.push_back(len);
      leg.directions.push_back(d);
      double r = std::numeric_limits<double>::max();
      for (int side = 0; side < 2; ++side)
        for (double t : {0.2, 0.35, 0.5, 0.65, 0.8}) {
          Vec3 p = J[k] + t * len * d;
          Vec3 dd = d;
          if (side) p = mirror(p), dd = mirror(dd);
          r = std::min(r, lateralRadius(dist, c + p, dd));
        }
      const double cap = opt.max_leg_link_widths_m.empty() ? opt.default_max_width_m
                                                           : opt.max_leg_link_widths_m[k];
      double w = std::min(cap, 2 * (r - margin));
      if (w < opt.min_width_m) {
        out.notes.push_back(std::string(which) + " " + tpl.leg[k].name + ": the body leaves " +
                            fmtMm(std::max(0.0, 2 * (r - margin))) +
                            " for the link's width; clamped to " + fmtMm(opt.min_width_m));
        w = opt.min_width_m;
      }
      leg.widths_m.push_back(w);
    }
    return leg;
  };
  out.front = embedLeg(0, "front");
  out.rear = embedLeg(2, "rear");

  // ---- tail and neck: straight chains from the torso box end to the branch tip ----
  auto chain = [&](const std::optional<SkeletalBranch>& br, int joints_n, double sign,
                   const char* what) -> std::optional<EmbeddedChain> {
    if (joints_n == 0) return std::nullopt;
    if (!br)
      throwBadInput(std::string("embedTemplate: template '") + tpl.name + "' has a " + what +
                    " chain but the body's skeletal line has no " + what + " branch");
    // Torso axis end + branch, from the centre outward.
    std::vector<Vec3> P;
    for (int i = 0; i < br->size(); ++i) P.push_back(br->points.row(i).transpose());
    Vec3 root = P.back();
    for (size_t i = 0; i < P.size(); ++i)
      if (sign * (P[i].x() - c.x()) >= a) {
        root = P[i];
        break;
      }
    // Straight from the root toward the branch tip, shortened (5% steps, to half) until
    // its centre line keeps clearance_m inside a curved or tapering branch.
    Vec3 seg = P.back() - root;
    auto clear = [&](const Vec3& s) {
      for (int i = 1; i <= 20; ++i)
        if (dist.depth(root + (i / 20.0) * s) < opt.clearance_m) return false;
      return true;
    };
    for (int it = 0; it < 14 && !clear(seg); ++it) seg *= 0.95;
    if (seg.norm() < 0.005 * joints_n)
      throwBadInput(std::string("embedTemplate: the ") + what + " branch ends within " +
                    fmtMm(seg.norm()) + " of the torso box; too short for " +
                    std::to_string(joints_n) + " links");
    EmbeddedChain ch;
    ch.root_m = root - c;
    ch.direction = seg.normalized();
    for (int s = 0; s < joints_n; ++s) {
      const double len = seg.norm() / joints_n;
      ch.lengths_m.push_back(len);
      double r = std::numeric_limits<double>::max();
      for (double t : {0.2, 0.5, 0.8})
        r = std::min(r, lateralRadius(dist, root + (s + t) * len * ch.direction, ch.direction));
      double w = std::min(opt.default_max_width_m, 2 * (r - margin));
      if (w < opt.min_width_m) {
        out.notes.push_back(std::string(what) + " link " + std::to_string(s + 1) +
                            ": the body leaves " + fmtMm(std::max(0.0, 2 * (r - margin))) +
                            "; clamped to " + fmtMm(opt.min_width_m));
        w = opt.min_width_m;
      }
      ch.widths_m.push_back(w);
    }
    return ch;
  };
  out.tail = chain(line.tail, tpl.tail_joints, -1.0, "tail");
  out.neck = chain(line.head, tpl.neck_joints, 1.0, "neck");
  out.embedding_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return out;
}

}  // namespace skinbot::design
