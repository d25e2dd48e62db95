#include "design/template_embedding.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>

#include "core/error.h"
#include "mesh/mesh_distance.h"

namespace skinbot::design {
namespace {

Vec3 mirror(const Vec3& p) { return Vec3(p.x(), -p.y(), p.z()); }

/// Distance from an inside point p along unit u to the surface, by sphere tracing on the
/// unsigned distance (each step is the empty ball's radius, so it never overshoots).
double trace(const mesh::MeshDistance& d, const Vec3& p, const Vec3& u) {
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
double lateralRadius(const mesh::MeshDistance& dist, const Vec3& p, const Vec3& d) {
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

/// A foot link shortened to stay inside a bent leg keeps room for a beam this wide (m).
constexpr double kMinShortenedWidth = 0.008;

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
  const mesh::MeshDistance dist(body);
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
          if (dist.signedDistance(p) <= -margin) continue;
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
  struct FitMove {
    size_t joint;       // template leg index whose joint moved
    double moved_m;     // how far up the limb
    bool fits;          // whether a fitting point was found
    double room_m;      // body depth left for the servo there (minus skin and clearance)
  };
  std::array<std::vector<FitMove>, 4> fit_moves;
  auto joints = [&](int q) {
    std::vector<Vec3> P{hipOf(q)};
    const LegPath& lp = paths[static_cast<size_t>(q)];
    // The polyline beyond the exit, from the hip on (skip points the hip already passed).
    for (const Vec3& p : lp.rest_W) P.push_back(p);
    const double S = polylineLength(P);
    std::vector<double> at{0.0};  // arc length of each joint, then of the foot tip
    for (size_t k = 0; k < nl; ++k)
      at.push_back(k + 1 == nl ? S : at.back() + tpl.leg[k].relative_length / rel_sum * S);
    // Servo fit: a joint whose servo does not fit where the template puts it moves up the
    // limb to the farthest point where it does (thin lower legs of a scanned animal); if
    // there is no such point below the joint above it, that joint moves up too, if that
    // makes room for both.
    if (opt.servo_fit_radius_m > 0) {
      const double need = opt.servo_fit_radius_m + margin;
      // The servo body runs from about a quarter of its length below the joint (the
      // shaft sits off its centre) to three quarters above it, into the parent link.
      const double L = opt.min_joint_spacing_m;
      auto fits = [&](double s) {
        for (double t : {-0.75, -0.5, -0.25, 0.0, 0.25})
          if (dist.signedDistance(along(P, std::clamp(s + t * L, 0.0, S))) > -need) return false;
        return true;
      };
      auto gap = [&](size_t k) {  // least spacing between joints k - 1 and k
        return std::min(L, tpl.leg[k - 1].relative_length / rel_sum * S);
      };
      // Farthest s in [lo, hi] (scanning down from hi) with pred(s); nullopt if none.
      auto farthest = [&](double lo, double hi, const auto& pred) -> std::optional<double> {
        constexpr int kSteps = 64;
        for (int i = 0; i <= kSteps; ++i) {
          const double s = hi - (hi - lo) * i / kSteps;
          if (pred(s)) return s;
        }
        return std::nullopt;
      };
      const std::vector<double> nominal = at;
      for (size_t k = 1; k < nl; ++k) {
        if (fits(at[k])) continue;
        if (auto s = farthest(at[k - 1] + gap(k), at[k], fits)) {
          at[k] = *s;
          continue;
        }
        if (k >= 2) {
          // Move joint k - 1 up as well: both must fit, gap(k) apart.
          const double lo = at[k - 2] + gap(k - 1) + gap(k);
          if (auto s = farthest(lo, at[k], [&](double x) { return fits(x) && fits(x - gap(k)); })) {
            at[k] = *s;
            at[k - 1] = std::min(at[k - 1], *s - gap(k));
            continue;
          }
        }
        at[k] = at[k - 1] + gap(k);
      }
      for (size_t k = 1; k < nl; ++k)
        if (at[k] != nominal[k])
          fit_moves[static_cast<size_t>(q)].push_back(
              {k, nominal[k] - at[k], fits(at[k]), -dist.signedDistance(along(P, at[k])) - margin});
    }
    std::vector<Vec3> J;
    for (size_t k = 0; k <= nl; ++k) J.push_back(k == nl ? P.back() : along(P, at[k]));
    for (Vec3& j : J) {
      j -= c;
      if (q % 2 == 1) j = mirror(j);
    }
    return J;
  };
  auto embedLeg = [&](int left, const char* which) {
    const std::vector<Vec3> JL = joints(left), JR = joints(left + 1);
    // Depth of a left-leg point (torso frame) and of its mirror image: the smaller.
    auto depthBoth = [&](const Vec3& p) {
      return std::min(-dist.signedDistance(c + p), -dist.signedDistance(c + mirror(p)));
    };
    // Right legs mirror the left ones: each joint is the point between the left leg's and the
    // mirrored right leg's that lies deepest inside both (their mean for a symmetric body).
    std::vector<Vec3> J(JL.size());
    for (size_t k = 0; k < J.size(); ++k) {
      double best = -std::numeric_limits<double>::infinity();
      for (double w : {0.5, 0.375, 0.625, 0.25, 0.75, 0.0, 1.0}) {
        const Vec3 p = (1 - w) * JL[k] + w * JR[k];
        const double d = depthBoth(p);
        if (d > best + 1e-4) best = d, J[k] = p;
      }
    }
    const double apart = (JL.back() - JR.back()).norm();
    if (apart > 2 * margin)
      out.notes.push_back(std::string(which) + " legs: the body's left and right feet are " +
                          fmtMm(apart) +
                          " apart from mirror images (an asymmetric stance); the mirrored "
                          "skeleton takes, joint by joint, the point between them deepest "
                          "inside both");
    // The last link runs straight to the foot tip; where the body's leg bends (a cow's
    // hock, above which the ankle moved for its servo) that line leaves the leg: shorten
    // the link until its centre line keeps skin + clearance inside on both sides. The
    // skeleton keeps the torso's height (EmbeddedSkeleton::p_WTorso), not the foot tip's.
    {
      const Vec3 a = J[nl - 1], full = J[nl] - J[nl - 1];
      auto inside = [&](double lambda) {
        // Up to 90 % of the way: the tip itself sits in the sole, foot_thickness_m deep.
        for (int i = 1; i <= 18; ++i) {
          const Vec3 p = a + (lambda * i / 20.0) * full;
          if (depthBoth(p) < margin + 0.5 * kMinShortenedWidth) return false;
        }
        return true;
      };
      double lambda = 1.0;
      while (lambda > 0.1 && !inside(lambda)) lambda -= 0.025;
      if (lambda < 1.0) {
        J[nl] = a + lambda * full;
        out.notes.push_back(std::string(which) + " " + tpl.leg[nl - 1].name + ": shortened by " +
                            fmtMm((1 - lambda) * full.norm()) +
                            " to stay inside the body's bent leg; the skin below it (to the "
                            "sole) is carried by the rubber alone");
      }
    }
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
        // The middle of the link: a tapering end (a hoof) is left to the part trimming.
        for (double t : {0.35, 0.5, 0.65}) {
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
  for (int q = 0; q < 4; ++q)
    for (const FitMove& m : fit_moves[static_cast<size_t>(q)])
      if (!m.fits)
        out.servo_misfits.push_back({kLegNames[static_cast<size_t>(q)], tpl.leg[m.joint].joint,
                                     m.room_m, opt.servo_fit_radius_m});
  for (int q = 0; q < 4; ++q)
    for (const FitMove& m : fit_moves[static_cast<size_t>(q)])
      out.notes.push_back(
          std::string(kLegNames[static_cast<size_t>(q)]) + " " + tpl.leg[m.joint].joint +
          ": moved " + fmtMm(m.moved_m) + " up the limb " +
          (m.fits ? "to where its servo fits ("
                  : "but found no point below the joint above it where its servo fits (") +
          fmtMm(m.room_m) + " of body depth for a " + fmtMm(opt.servo_fit_radius_m) +
          " servo half-diagonal)");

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
        if (dist.signedDistance(root + (i / 20.0) * s) > -opt.clearance_m) return false;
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
