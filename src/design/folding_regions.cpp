#include "design/folding_regions.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/timer.h"
#include "io/config.h"
#include "mesh/mesh_check.h"

namespace skinbot::design {
namespace {

constexpr double kPi = std::numbers::pi;
/// Teeth must stay this many shell thicknesses wide (two thicknesses plus a core).
constexpr double kToothThicknessFactor = 2.4;
/// Radial window of a side: surface points within [kInner, kOuter] x its radius are cut.
constexpr double kInner = 0.5, kOuter = 1.5, kOuterFade = 0.15;
/// Tangential relaxation rounds of the vertices the refinement made.
constexpr int kRelaxRounds = 3;

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

double wrapAngle(double a) { return std::remainder(a, 2 * kPi); }

/// Cylindrical coordinates of p about the joint axis.
struct Cyl {
  double axial, rho, theta;
};
Cyl cylindrical(const FoldingGeometry& g, const Vec3& p) {
  const Vec3 q = p - g.p_WJ;
  const double a = q.dot(g.axis_W);
  const Vec3 r = q - a * g.axis_W;
  return {a, r.norm(), std::atan2(r.dot(g.side_W), r.dot(g.bend_W))};
}

double sideAngle(int s) { return s == 0 ? 0.0 : kPi; }

/// Shell thickness the skin would have at height z by default (foot-zone rule).
double defaultThickness(const RobotSpec& robot, double z) {
  return skinThicknessAt(z, robot.skin, robot.foot_zone_height_m, SkinShellOptions{}.foot_blend_m);
}

void validateSpec(const FoldingRegionSpec& s) {
  auto bad = [&](const std::string& what) {
    throwBadInput("folding region at joint '" + s.joint + "': " + what);
  };
  if (!(s.tooth_depth_m > 0 && s.tooth_depth_m <= 0.05)) bad("tooth_depth_m must be in (0, 0.05]");
  if (!(s.tooth_width_m > 0 && s.tooth_width_m <= 0.1)) bad("tooth_width_m must be in (0, 0.1]");
  if (!(s.flank_width_m > 0 && s.flank_width_m < s.gap_width_m))
    bad("flank_width_m must be in (0, gap_width_m) (got " + std::to_string(s.flank_width_m) +
        " and " + std::to_string(s.gap_width_m) + ")");
  if (!(s.flank_width_m < s.tooth_width_m)) bad("flank_width_m must be < tooth_width_m");
  if (s.tooth_count < 1 || s.tooth_count > 12) bad("tooth_count must be in [1, 12]");
  if (!(s.axial_half_width_m > 0)) bad("axial_half_width_m must be > 0");
  if (!(s.axial_fade_m > 0 && s.axial_fade_m <= s.axial_half_width_m))
    bad("axial_fade_m must be in (0, axial_half_width_m]");
  if (!(s.clearance_radius_m >= 0)) bad("clearance_radius_m must be >= 0");
  if (!(s.shell_thickness_m >= 0)) bad("shell_thickness_m must be >= 0 (0 = skin default)");
  if (!(s.edges_per_width >= 1)) bad("edges_per_width must be >= 1");
}

/// True if p may be touched by the grooves of g (with a margin of `margin` m), for the
/// refinement.
bool nearGrooves(const FoldingGeometry& g, const Vec3& p, double margin) {
  const Cyl c = cylindrical(g, p);
  const FoldingRegionSpec& s = g.spec;
  if (std::abs(c.axial) > s.axial_half_width_m + margin) return false;
  for (int side = 0; side < 2; ++side) {
    const double r = g.surface_radius_m[side];
    if (r <= 0 || c.rho < kInner * r - margin || c.rho > kOuter * r + margin) continue;
    const double reach = (0.5 * (s.gap_width_m + s.flank_width_m) + margin) / r;
    for (double a : g.groove_angle_rad[side])
      if (std::abs(wrapAngle(c.theta - a)) <= reach) return true;
  }
  return false;
}

/// Conforming red-green refinement: each round splits the edges longer than max_edge of
/// faces with a vertex in the zone, closes the marks (a face with two split edges gets its
/// third split too), then splits faces 1-to-2 (one marked edge) or 1-to-4 (three).
/// Midpoints lie on the old faces, so the surface (and its area) is unchanged.
TriMesh refineWhere(const TriMesh& in, const std::vector<const FoldingGeometry*>& regions,
                    double margin, int max_rounds, int& rounds) {
  TriMesh m = in;
  auto inZone = [&](int v) {
    for (const FoldingGeometry* g : regions)
      if (nearGrooves(*g, m.V.row(v).transpose(), margin)) return true;
    return false;
  };
  auto edgeMax = [&](int v) {  // smallest limit of the regions v is near
    double L = std::numeric_limits<double>::infinity();
    for (const FoldingGeometry* g : regions)
      if (nearGrooves(*g, m.V.row(v).transpose(), margin))
        L = std::min(
            L, std::min(g->spec.tooth_width_m, g->spec.gap_width_m) / g->spec.edges_per_width);
    return L;
  };
  rounds = 0;
  for (; rounds < max_rounds; ++rounds) {
    const int nv = m.numVertices(), nf = m.numFaces();
    std::vector<char> zone(static_cast<size_t>(nv));
    std::vector<double> limit(static_cast<size_t>(nv));
    for (int v = 0; v < nv; ++v) {
      zone[static_cast<size_t>(v)] = inZone(v);
      limit[static_cast<size_t>(v)] = zone[static_cast<size_t>(v)] ? edgeMax(v) : 0;
    }
    std::map<std::pair<int, int>, int> mid;  // marked edge -> midpoint row (-1 until made)
    auto key = [](int a, int b) { return std::make_pair(std::min(a, b), std::max(a, b)); };
    for (int f = 0; f < nf; ++f) {
      double L = std::numeric_limits<double>::infinity();
      for (int c = 0; c < 3; ++c)
        if (zone[static_cast<size_t>(m.F(f, c))])
          L = std::min(L, limit[static_cast<size_t>(m.F(f, c))]);
      if (!std::isfinite(L)) continue;
      for (int c = 0; c < 3; ++c) {
        const int a = m.F(f, c), b = m.F(f, (c + 1) % 3);
        if ((m.V.row(a) - m.V.row(b)).norm() > L) mid.emplace(key(a, b), -1);
      }
    }
    if (mid.empty()) break;
    for (bool changed = true; changed;) {  // closure: no face keeps exactly two marks
      changed = false;
      for (int f = 0; f < nf; ++f) {
        int marked = 0;
        for (int c = 0; c < 3; ++c)
          marked += mid.count(key(m.F(f, c), m.F(f, (c + 1) % 3))) ? 1 : 0;
        if (marked == 2)
          for (int c = 0; c < 3; ++c)
            changed |= mid.emplace(key(m.F(f, c), m.F(f, (c + 1) % 3)), -1).second;
      }
    }
    int next = nv;
    for (auto& [e, row] : mid) row = next++;
    MatX3 V(next, 3);
    V.topRows(nv) = m.V;
    for (const auto& [e, row] : mid) V.row(row) = 0.5 * (m.V.row(e.first) + m.V.row(e.second));
    std::vector<std::array<int, 3>> F;
    F.reserve(static_cast<size_t>(nf) * 2);
    for (int f = 0; f < nf; ++f) {
      int mids[3], marked = 0;
      for (int c = 0; c < 3; ++c) {
        const auto it = mid.find(key(m.F(f, c), m.F(f, (c + 1) % 3)));
        mids[c] = it == mid.end() ? -1 : it->second;
        marked += mids[c] >= 0 ? 1 : 0;
      }
      const int a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
      if (marked == 0) {
        F.push_back({a, b, c});
      } else if (marked == 3) {  // mids[0] on ab, mids[1] on bc, mids[2] on ca
        F.push_back({a, mids[0], mids[2]});
        F.push_back({mids[0], b, mids[1]});
        F.push_back({mids[2], mids[1], c});
        F.push_back({mids[0], mids[1], mids[2]});
      } else {  // one marked edge k: split from the opposite corner
        const int k = mids[0] >= 0 ? 0 : mids[1] >= 0 ? 1 : 2;
        const int p0 = m.F(f, k), p1 = m.F(f, (k + 1) % 3), p2 = m.F(f, (k + 2) % 3);
        F.push_back({p0, mids[k], p2});
        F.push_back({mids[k], p1, p2});
      }
    }
    m.V = std::move(V);
    m.F.resize(static_cast<Eigen::Index>(F.size()), 3);
    for (size_t i = 0; i < F.size(); ++i)
      m.F.row(static_cast<Eigen::Index>(i)) << F[i][0], F[i][1], F[i][2];
  }
  return m;
}

double faceArea(const TriMesh& m, int f) {
  const Vec3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
  return 0.5 * (b - a).cross(c - a).norm();
}

}  // namespace

std::vector<FoldingRegionSpec> defaultFoldingRegions(const RobotSpec& robot) {
  std::vector<FoldingRegionSpec> out;
  for (const SkeletonLink& l : robot.links)
    if (l.joint_kind == "ankle") {
      FoldingRegionSpec s;
      s.joint = l.joint_name;
      // The ankle sits on the foot-zone boundary (8 mm below it): the folds get the body's
      // skin thickness so that 8 mm deep grooves keep teeth of solid rubber between them.
      s.shell_thickness_m = robot.skin.thickness_m;
      out.push_back(s);
    }
  return out;
}

FoldingGeometry resolveFoldingRegion(const TriMesh& outer, const RobotSpec& robot,
                                     const FoldingRegionSpec& spec) {
  validateSpec(spec);
  FoldingGeometry g;
  g.spec = spec;
  g.link = -1;
  std::string names;
  for (size_t i = 0; i < robot.links.size(); ++i) {
    if (robot.links[i].joint_name == spec.joint) g.link = static_cast<int>(i);
    if (!robot.links[i].joint_name.empty()) names += " " + robot.links[i].joint_name;
  }
  auto bad = [&](const std::string& what) {
    throwBadInput("folding region at joint '" + spec.joint + "' of robot '" + robot.name +
                  "': " + what);
  };
  if (g.link < 0) bad("no such joint (joints:" + names + ")");
  const SkeletonLink& l = robot.links[static_cast<size_t>(g.link)];
  g.p_WJ = l.p_WJ;
  g.axis_W = l.axis_W.normalized();
  Vec3 d = l.direction_W;
  if (l.parent >= 0 && robot.links[static_cast<size_t>(l.parent)].kind != "torso")
    d += robot.links[static_cast<size_t>(l.parent)].direction_W;
  d -= d.dot(g.axis_W) * g.axis_W;
  if (d.norm() < 1e-6) d = l.direction_W - l.direction_W.dot(g.axis_W) * g.axis_W;
  if (d.norm() < 1e-6) bad("the link runs along the joint axis: no bending side");
  g.bend_W = g.axis_W.cross(d.normalized()).normalized();
  g.side_W = g.axis_W.cross(g.bend_W);

  // Surface radius on each side: the nearest surface vertex in a narrow wedge around the
  // side's centre line, near the joint's axial centre (widened for coarse meshes).
  const int sides = spec.both_sides ? 2 : 1;
  for (int s = 0; s < sides; ++s) {
    double r = std::numeric_limits<double>::infinity();
    for (double wedge : {0.26, 0.52, 0.8}) {
      for (int v = 0; v < outer.numVertices(); ++v) {
        const Cyl c = cylindrical(g, outer.V.row(v).transpose());
        if (std::abs(c.axial) <= 0.5 * spec.axial_half_width_m &&
            std::abs(wrapAngle(c.theta - sideAngle(s))) <= wedge && c.rho > 1e-4)
          r = std::min(r, c.rho);
      }
      if (std::isfinite(r)) break;
    }
    if (!std::isfinite(r))
      bad("no skin surface found around the joint on side " + std::to_string(s));
    g.surface_radius_m[s] = r;
    const double bottom = r - spec.tooth_depth_m;
    if (bottom < spec.clearance_radius_m)
      bad("the groove bottom would be " + std::to_string(bottom * 1e3) +
          " mm from the axis (surface radius " + std::to_string(r * 1e3) + " mm, depth " +
          std::to_string(spec.tooth_depth_m * 1e3) + " mm), inside clearance_radius_m = " +
          std::to_string(spec.clearance_radius_m * 1e3) + " mm: reduce tooth_depth_m");
    const double pitch = (spec.tooth_width_m + spec.gap_width_m) / r;
    if (spec.tooth_count * pitch > 0.8 * kPi)
      bad(std::to_string(spec.tooth_count) + " teeth of pitch " +
          std::to_string((spec.tooth_width_m + spec.gap_width_m) * 1e3) +
          " mm span more than 144 degrees of a side of radius " + std::to_string(r * 1e3) +
          " mm: use fewer or narrower teeth");
    for (int k = 0; k < spec.tooth_count; ++k)
      g.groove_angle_rad[s].push_back(
          wrapAngle(sideAngle(s) + (k - 0.5 * (spec.tooth_count - 1)) * pitch));
  }
  // Shell thickness under the region: the thickest the foot-zone rule gives on its patch.
  g.thickness_m = spec.shell_thickness_m;
  if (g.thickness_m <= 0) {
    g.thickness_m = defaultThickness(robot, g.p_WJ.z());
    for (int v = 0; v < outer.numVertices(); ++v)
      if (grooveDepthAt(g, outer.V.row(v).transpose()) > 0)
        g.thickness_m = std::max(g.thickness_m, defaultThickness(robot, outer.V(v, 2)));
  }
  // The hollowing comes after the cut: every tooth must hold two shell thicknesses at the
  // top (width minus a flank) and at the groove bottom (radially scaled).
  for (int s = 0; s < sides; ++s) {
    const double r = g.surface_radius_m[s];
    const double top = spec.tooth_width_m - spec.flank_width_m;
    const double bottom = (spec.tooth_width_m + spec.flank_width_m) * (r - spec.tooth_depth_m) / r;
    const double need = kToothThicknessFactor * g.thickness_m;
    if (std::min(top, bottom) < need)
      bad("teeth are " + std::to_string(std::min(top, bottom) * 1e3) +
          " mm wide (top or groove bottom) but the " + std::to_string(g.thickness_m * 1e3) +
          " mm shell hollowed under them needs >= " + std::to_string(need * 1e3) +
          " mm: raise tooth_width_m, or lower tooth_depth_m or shell_thickness_m");
  }
  return g;
}

double grooveDepthAt(const FoldingGeometry& g, const Vec3& p_W) {
  const FoldingRegionSpec& s = g.spec;
  const Cyl c = cylindrical(g, p_W);
  if (std::abs(c.axial) >= s.axial_half_width_m) return 0;
  const double h = smoothstep((s.axial_half_width_m - std::abs(c.axial)) / s.axial_fade_m);
  double best = 0;
  for (int side = 0; side < 2; ++side) {
    const double r = g.surface_radius_m[side];
    if (r <= 0 || c.rho < kInner * r || c.rho > kOuter * r) continue;
    const double w = smoothstep((kOuter * r - c.rho) / (kOuterFade * r));
    const double a_in = 0.5 * (s.gap_width_m - s.flank_width_m) / r;
    const double a_out = 0.5 * (s.gap_width_m + s.flank_width_m) / r;
    for (double a : g.groove_angle_rad[side]) {
      const double u = std::abs(wrapAngle(c.theta - a));
      const double prof = u <= a_in ? 1.0 : smoothstep((a_out - u) / (a_out - a_in));
      best = std::max(best, prof * h * w);
    }
  }
  const double depth = s.tooth_depth_m * best;
  return std::clamp(depth, 0.0, std::max(0.0, c.rho - s.clearance_radius_m));
}

TriMesh applyFoldingRegions(const TriMesh& outer, const RobotSpec& robot,
                            const std::vector<FoldingRegionSpec>& specs, FoldingReport* report) {
  FoldingReport rep;
  const mesh::MeshReport chk = mesh::checkMesh(outer);
  if (!chk.watertight())
    throwBadInput("applyFoldingRegions: the surface must be closed, manifold and outward (" +
                  std::to_string(chk.problems().size()) + " problems)");
  rep.vertices_before = outer.numVertices();
  rep.faces_before = outer.numFaces();
  rep.area_before_m2 = chk.area_m2;
  std::vector<FoldingGeometry> geo;
  for (const FoldingRegionSpec& s : specs)
    if (s.enabled) geo.push_back(resolveFoldingRegion(outer, robot, s));

  // Stage 1: local refinement.
  double t0 = nowSeconds();
  std::vector<const FoldingGeometry*> ptrs;
  double margin = 0;
  for (const FoldingGeometry& g : geo) {
    ptrs.push_back(&g);
    margin = std::max(margin, g.spec.flank_width_m);
  }
  TriMesh m = geo.empty() ? outer : refineWhere(outer, ptrs, margin, 8, rep.refinement_rounds);
  rep.refine_s = nowSeconds() - t0;

  // Stage 2: the cut. Only the connected surface patch around each joint is moved (the
  // window about the axis may also catch other body parts, e.g. the torso near a knee).
  t0 = nowSeconds();
  const int nv = m.numVertices();
  std::vector<std::vector<int>> nbr(static_cast<size_t>(nv));
  for (int f = 0; f < m.numFaces(); ++f)
    for (int c = 0; c < 3; ++c) {
      nbr[static_cast<size_t>(m.F(f, c))].push_back(m.F(f, (c + 1) % 3));
      nbr[static_cast<size_t>(m.F(f, (c + 1) % 3))].push_back(m.F(f, c));
    }
  // The red-green splits leave obtuse triangles; relax the new vertices tangentially (the
  // input's vertices stay put), a few Jacobi steps of half the tangential Laplacian.
  for (int round = 0; round < kRelaxRounds; ++round) {
    MatX3 N = MatX3::Zero(nv, 3);
    for (int f = 0; f < m.numFaces(); ++f) {
      const Vec3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
      const Vec3 n = (b - a).cross(c - a);
      for (int k = 0; k < 3; ++k) N.row(m.F(f, k)) += n.transpose();
    }
    MatX3 next = m.V;
    for (int v = outer.numVertices(); v < nv; ++v) {
      Vec3 c = Vec3::Zero();
      for (int u : nbr[static_cast<size_t>(v)]) c += m.V.row(u).transpose();
      c /= static_cast<double>(nbr[static_cast<size_t>(v)].size());
      const Vec3 n = N.row(v).transpose().normalized();
      Vec3 d = c - m.V.row(v).transpose();
      d -= d.dot(n) * n;
      next.row(v) += 0.5 * d.transpose();
    }
    m.V = next;
  }
  const TriMesh smooth = m;
  std::vector<char> moved_any(static_cast<size_t>(nv), 0);
  for (const FoldingGeometry& g : geo) {
    FoldingJointReport jr;
    jr.joint = g.spec.joint;
    jr.geometry = g;
    jr.grooves_planned = g.spec.tooth_count * (g.spec.both_sides ? 2 : 1);
    VecX depth = VecX::Zero(nv);
    for (int v = 0; v < nv; ++v) depth[v] = grooveDepthAt(g, smooth.V.row(v).transpose());
    // Components of the cut vertices that reach within 1.2 x radius of the joint.
    std::vector<int> comp(static_cast<size_t>(nv), -1);
    std::vector<char> keep;
    const double reach = 1.2 * std::max(g.surface_radius_m[0], g.surface_radius_m[1]);
    for (int v = 0; v < nv; ++v) {
      if (depth[v] <= 0 || comp[static_cast<size_t>(v)] >= 0) continue;
      const int id = static_cast<int>(keep.size());
      keep.push_back(0);
      std::vector<int> stack = {v};
      comp[static_cast<size_t>(v)] = id;
      while (!stack.empty()) {
        const int u = stack.back();
        stack.pop_back();
        if ((smooth.V.row(u).transpose() - g.p_WJ).norm() <= reach) keep.back() = 1;
        for (int w : nbr[static_cast<size_t>(u)])
          if (depth[w] > 0 && comp[static_cast<size_t>(w)] < 0) {
            comp[static_cast<size_t>(w)] = id;
            stack.push_back(w);
          }
      }
    }
    std::vector<char> groove_hit(g.groove_angle_rad[0].size() + g.groove_angle_rad[1].size(), 0);
    for (int v = 0; v < nv; ++v) {
      if (depth[v] <= 0 || !keep[static_cast<size_t>(comp[static_cast<size_t>(v)])]) continue;
      if (moved_any[static_cast<size_t>(v)])
        throwBadInput("folding regions at joints overlap at vertex " + std::to_string(v) +
                      " (joint '" + g.spec.joint + "')");
      moved_any[static_cast<size_t>(v)] = 1;
      const Vec3 p = smooth.V.row(v).transpose();
      const Vec3 q = p - g.p_WJ;
      const Vec3 radial = q - q.dot(g.axis_W) * g.axis_W;
      m.V.row(v) = (p - depth[v] * radial.normalized()).transpose();
      jr.vertices.push_back(v);
      jr.max_depth_m = std::max(jr.max_depth_m, depth[v]);
      if (depth[v] >= 0.9 * g.spec.tooth_depth_m) {
        const double th = cylindrical(g, p).theta;
        size_t k = 0;
        for (int s = 0; s < 2; ++s)
          for (double a : g.groove_angle_rad[s]) {
            if (std::abs(wrapAngle(th - a)) < 0.5 * g.spec.gap_width_m / g.surface_radius_m[s])
              groove_hit[k] = 1;
            ++k;
          }
      }
    }
    jr.vertices_moved = static_cast<int>(jr.vertices.size());
    for (char h : groove_hit) jr.grooves_cut += h;
    rep.joints.push_back(std::move(jr));
  }
  // Area added per joint: faces touching its moved vertices, after minus before.
  for (FoldingJointReport& jr : rep.joints) {
    std::vector<char> mine(static_cast<size_t>(nv), 0);
    for (int v : jr.vertices) mine[static_cast<size_t>(v)] = 1;
    for (int f = 0; f < m.numFaces(); ++f)
      if (mine[static_cast<size_t>(m.F(f, 0))] || mine[static_cast<size_t>(m.F(f, 1))] ||
          mine[static_cast<size_t>(m.F(f, 2))])
        jr.area_added_m2 += faceArea(m, f) - faceArea(smooth, f);
  }
  rep.cut_s = nowSeconds() - t0;
  const mesh::MeshReport after = mesh::checkMesh(m);
  if (!after.watertight()) {
    std::string msg = "applyFoldingRegions: the folded surface is not watertight:";
    for (const auto& p : after.problems()) msg += " " + p + ";";
    throwNumerical(msg);
  }
  rep.vertices_after = m.numVertices();
  rep.faces_after = m.numFaces();
  rep.area_after_m2 = after.area_m2;
  if (report) *report = std::move(rep);
  return m;
}

SkinBody foldedSkinBody(const mesh::ImplicitShape& shape, const RobotSpec& robot,
                        const TriMesh& folded, const FoldingReport& report) {
  SkinBody body = skinBodyFromShape(shape, robot.skin);
  body.skip_medial_clamp.assign(static_cast<size_t>(folded.numVertices()), 0);
  std::vector<FoldingGeometry> thick;
  for (const FoldingJointReport& j : report.joints) {
    for (int v : j.vertices) {
      if (v >= folded.numVertices())
        throwBadInput("foldedSkinBody: the report does not belong to this mesh (vertex " +
                      std::to_string(v) + " of " + std::to_string(folded.numVertices()) + ")");
      body.skip_medial_clamp[static_cast<size_t>(v)] = 1;
    }
    if (j.geometry.spec.shell_thickness_m > 0) thick.push_back(j.geometry);
  }
  // The override holds over the region's window and blends into the default rule over
  // kThicknessBlend outside it (so the inner surface does not step).
  constexpr double kThicknessBlend = 0.008;
  if (!thick.empty())
    body.thickness_m_at = [thick, skin = robot.skin,
                           zone = robot.foot_zone_height_m](const Vec3& p) {
      const double dflt = skinThicknessAt(p.z(), skin, zone, SkinShellOptions{}.foot_blend_m);
      for (const FoldingGeometry& g : thick) {
        const Cyl c = cylindrical(g, p);
        const double r = std::max(g.surface_radius_m[0], g.surface_radius_m[1]);
        const double w =
            smoothstep((g.spec.axial_half_width_m + kThicknessBlend - std::abs(c.axial)) /
                       kThicknessBlend) *
            smoothstep((kOuter * r + kThicknessBlend - c.rho) / kThicknessBlend);
        if (w > 0) return dflt + w * (g.spec.shell_thickness_m - dflt);
      }
      return 0.0;
    };
  return body;
}

void measureFoldingShell(const SkinShell& shell, FoldingReport& report) {
  for (FoldingJointReport& j : report.joints) {
    j.min_thickness_m = std::numeric_limits<double>::infinity();
    j.mean_thickness_m = 0;
    for (int v : j.vertices) {
      if (v >= shell.surface_vertices)
        throwBadInput("measureFoldingShell: the shell was not built on the folded surface");
      j.min_thickness_m = std::min(j.min_thickness_m, shell.thickness_m[v]);
      j.mean_thickness_m += shell.thickness_m[v];
    }
    if (j.vertices.empty())
      j.min_thickness_m = 0;
    else
      j.mean_thickness_m /= static_cast<double>(j.vertices.size());
  }
}

std::vector<FoldingRegionSpec> readFoldingRegions(const io::ConfigSection& skin) {
  std::vector<FoldingRegionSpec> out;
  for (const io::ConfigSection& t : skin.tables("folding_region", true)) {
    FoldingRegionSpec s;
    s.joint = t.string("joint");
    s.enabled = t.boolean("enabled", s.enabled);
    s.tooth_depth_m = t.number("tooth_depth_m", 1e-4, 0.05, s.tooth_depth_m);
    s.tooth_width_m = t.number("tooth_width_m", 1e-4, 0.1, s.tooth_width_m);
    s.gap_width_m = t.number("gap_width_m", 1e-4, 0.1, s.gap_width_m);
    s.flank_width_m = t.number("flank_width_m", 1e-4, 0.1, s.flank_width_m);
    s.tooth_count = t.integer("tooth_count", 1, 12, s.tooth_count);
    s.both_sides = t.boolean("both_sides", s.both_sides);
    s.axial_half_width_m = t.number("axial_half_width_m", 1e-3, 0.2, s.axial_half_width_m);
    s.axial_fade_m = t.number("axial_fade_m", 1e-4, 0.2, s.axial_fade_m);
    s.clearance_radius_m = t.number("clearance_radius_m", 0.0, 0.2, s.clearance_radius_m);
    s.shell_thickness_m = t.number("shell_thickness_m", 0.0, 0.05, s.shell_thickness_m);
    t.finish();
    try {
      validateSpec(s);
    } catch (const Error& e) {
      throwBadInput(t.where("joint") + ": " + e.what());
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace skinbot::design
