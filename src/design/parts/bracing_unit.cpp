#include "design/parts/bracing_unit.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/error.h"
#include "design/glue_vertices.h"
#include "design/skin_shell.h"
#include "mesh/mesh_boolean.h"
#include "mesh/mesh_check.h"
#include "mesh/mesh_primitives.h"
#include "mesh/remove_slivers.h"

namespace skinbot::design {
namespace {

void validate(const BracingOptions& o, double band_start, double band_end) {
  auto bad = [](const std::string& m) { throwBadInput("BracingOptions." + m); };
  if (!(o.gap_m >= 0 && o.gap_m <= 0.003)) bad("gap_m must be in [0, 0.003] m");
  if (!(o.radial_margin_m >= 0)) bad("radial_margin_m must be >= 0");
  if (!(o.link_clearance_m >= 0)) bad("link_clearance_m must be >= 0");
  if (o.holes < 0) bad("holes must be >= 0");
  if (!(o.hole_diameter_fraction > 0 && o.hole_diameter_fraction <= 0.8))
    bad("hole_diameter_fraction must be in (0, 0.8]");
  if (!(o.hole_glue_margin_m >= 0)) bad("hole_glue_margin_m must be >= 0");
  if (o.cylinder_segments < 8) bad("cylinder_segments must be >= 8");
  if (!(band_start >= 0 && band_start < band_end && band_end <= 1))
    throwBadInput("buildBracingUnit: band must satisfy 0 <= start < end <= 1");
}

/// Moves every vertex by `gap` against its area-weighted vertex normal.
TriMesh offsetInward(const TriMesh& m, double gap) {
  MatX3 N = MatX3::Zero(m.numVertices(), 3);
  for (int f = 0; f < m.numFaces(); ++f) {
    const Vec3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const Vec3 n = (b - a).cross(c - a);  // 2 x area x unit normal
    for (int k = 0; k < 3; ++k) N.row(m.F(f, k)) += n.transpose();
  }
  TriMesh r = m;
  for (int v = 0; v < m.numVertices(); ++v) {
    const double len = N.row(v).norm();
    if (len > 0) r.V.row(v) -= gap * N.row(v) / len;
  }
  return r;
}

}  // namespace

TriMesh skinInnerSolid(const SkinShell& shell) {
  TriMesh m;
  const int n = shell.surface_vertices;
  m.V.resize(n, 3);
  for (int i = 0; i < n; ++i) m.V.row(i) = shell.tets.V.row(shell.innerVertex(i));
  // inner_faces index the shell's vertex array; map to 0..n-1.
  m.F = shell.inner_faces.array() - shell.layers * n;
  if (m.F.minCoeff() < 0 || m.F.maxCoeff() >= n)
    throwInternal("skinInnerSolid: inner faces do not index the inner layer");
  if (mesh::checkMesh(m, 0.0).signed_volume_m3 < 0) m.F.col(1).swap(m.F.col(2));
  return m;
}

BracingUnit buildBracingUnit(const RobotSpec& robot, int link, const LinkPart& part,
                             const TriMesh& inner_solid, const std::vector<Vec3>& glue_points_W,
                             double band_start, double band_end, const BracingOptions& o) {
  validate(o, band_start, band_end);
  const SkeletonLink& l = robot.links.at(static_cast<size_t>(link));
  if (glue_points_W.empty())
    throwBadInput("buildBracingUnit: link '" + l.name + "' has no glue points");
  BracingUnit u;
  u.link = link;
  u.link_name = l.name;

  double r_max = 0;
  for (const Vec3& p : glue_points_W) r_max = std::max(r_max, linkSegmentDistance(l, p));
  u.outer_radius_m = r_max + o.radial_margin_m;

  const Vec3 d = l.direction_W.normalized();
  const Vec3 s0 = l.p_WJ + (l.start_offset_m + band_start * l.length_m) * d;
  const Vec3 s1 = l.p_WJ + (l.start_offset_m + band_end * l.length_m) * d;
  const double band_len = (s1 - s0).norm();
  const mesh::Frame band = mesh::frameWithZAxis(0.5 * (s0 + s1), d);

  std::vector<mesh::BooleanStep> steps;
  steps.push_back({mesh::BooleanOp::kIntersection,
                   mesh::makeCylinder(u.outer_radius_m, band_len, o.cylinder_segments, band),
                   "glue band cylinder"});
  steps.push_back(
      {mesh::BooleanOp::kDifference, part.beam.mesh(o.link_clearance_m), "beam clearance"});
  for (const MotorBay& b : part.bays)
    steps.push_back({mesh::BooleanOp::kDifference, b.housing.mesh(o.link_clearance_m),
                     "housing clearance of " + b.joint_name});

  // Radial weight-saving holes from the link's axis outward, between the glue vertices.
  const double beam_r = 0.5 * std::min(part.beam.size_m.y(), part.beam.size_m.z());
  double dia = o.hole_diameter_fraction * band_len;
  if (o.holes > 0) dia = std::min(dia, 0.6 * 2 * std::numbers::pi * beam_r / o.holes);
  const double hole_len = u.outer_radius_m + 0.005;
  for (int k = 0; k < o.holes; ++k) {
    const double th = 2 * std::numbers::pi * (k + 0.5) / o.holes;
    const Vec3 e = std::cos(th) * band.R_WF.col(0) + std::sin(th) * band.R_WF.col(1);
    bool blocked = false;
    for (const Vec3& g : glue_points_W) {
      const Vec3 q = g - band.p_WF;
      const double along = q.dot(e);
      const double off = (q - along * e).norm();
      if (along > 0 && off < 0.5 * dia + o.hole_glue_margin_m) blocked = true;
    }
    if (blocked) continue;
    steps.push_back({mesh::BooleanOp::kDifference,
                     mesh::makeCylinder(0.5 * dia, hole_len, 16,
                                        mesh::frameWithZAxis(band.p_WF + 0.5 * hole_len * e, e)),
                     "weight-saving hole " + std::to_string(k)});
    ++u.holes_drilled;
  }
  const TriMesh outer = o.gap_m > 0 ? offsetInward(inner_solid, o.gap_m) : inner_solid;
  u.mesh_W = mesh::applyBooleans(outer, steps, "skin inner surface (bracing of '" + l.name + "')");
  if (u.mesh_W.numFaces() > 0) {
    mesh::MeshReport rep = mesh::checkMesh(u.mesh_W);
    if (!rep.watertight() && rep.degenerate_faces > 0 && rep.closed() && rep.manifold()) {
      // A needle left by rounding the exact result: collapse it (far below print resolution)
      // and check again.
      mesh::cleanRoundedBoolean(u.mesh_W);
      rep = mesh::checkMesh(u.mesh_W);
    }
    if (!rep.watertight()) {
      std::string msg = "buildBracingUnit: the unit of link '" + l.name + "' is not watertight:";
      for (const std::string& p : rep.problems()) msg += " " + p + ";";
      throwNumerical(msg);
    }
    u.volume_m3 = rep.signed_volume_m3;
    u.components = rep.components;
  }
  u.mesh_L = mesh::translatedMesh(u.mesh_W, -l.p_WJ);
  return u;
}

}  // namespace skinbot::design
