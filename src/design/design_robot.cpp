#include "design/design_robot.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>

#include "core/error.h"
#include "core/log.h"
#include "design/body_shape.h"
#include "mesh/mesh_boolean.h"
#include "mesh/mesh_check.h"
#include "mesh/mesh_distance.h"
#include "mesh/remesh.h"
#include "mesh/remesh_implicit.h"
#include "mesh/remove_slivers.h"
#include "mesh/surface_dilation.h"
#include "mesh/surface_smoothing.h"

namespace skinbot::design {

namespace {

std::string fmt(double v, int prec = 3) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

/// The skin's outer surface at about `surface_vertices` vertices and the SkinBody under it.
void buildOuterSurface(const RobotSpec& robot, int surface_vertices, bool cut_soles,
                       const FlatSoleOptions& sole_options, DesignedRobot& out,
                       std::unique_ptr<BodyShape>& shape,
                       std::shared_ptr<mesh::MeshDistance>& body_distance) {
  if (robot.body.shape) {
    shape = std::make_unique<BodyShape>(loadBodyShape(*robot.body.shape, robot));
    mesh::RemeshOptions ro;
    ro.target_vertices = surface_vertices;
    ro.target_edge_length_m = 0.012;
    out.smooth_surface = mesh::remeshImplicit(shape->shape, ro);
  } else {
    // A mesh body: isotropic remeshing to the resolution (faces = 2 V - 4 for genus 0),
    // Taubin smoothing, then relaxation of spikes and pinches that no offset direction
    // leaves inward (they would invert the prisms under them at any thickness).
    const int faces = 2 * surface_vertices - 4;
    auto prepare = [&](const TriMesh& body) {
      out.smooth_surface = mesh::remeshToFaceCount(body, faces);
      mesh::taubinSmooth(out.smooth_surface, 10);
      out.surface_relax = mesh::relaxInvisibleVertices(out.smooth_surface);
    };
    prepare(robot.body_mesh);
    if (out.surface_relax.invisible_final > 0) {
      // Sheets thinner than the mesh resolution (ears, a tail tip) keep knife edges that
      // relaxing cannot open: dilate the body by half an edge length and mesh it again.
      const double edge = mesh::triangleQuality(out.smooth_surface).mean_edge_m;
      out.body_dilation_m = 0.5 * edge;
      const int before = out.surface_relax.invisible_final;
      prepare(mesh::dilateSurface(robot.body_mesh, out.body_dilation_m, out.body_dilation_m));
      out.warnings.push_back(
          "the body has sheets thinner than the skin mesh resolution (" + std::to_string(before) +
          " surface vertices had no inward offset direction): the body was dilated by " +
          fmt(1e3 * out.body_dilation_m, 2) + " mm before meshing the skin");
    }
    // The robot stands on the ground plane z = 0: skin below it (a dilated or remeshed foot
    // bulging under the body's lowest point) is pressed flat onto it, as a sole would be cut.
    double below_m = 0;
    int pressed = 0;
    for (int v = 0; v < out.smooth_surface.numVertices(); ++v)
      if (out.smooth_surface.V(v, 2) < 0) {
        below_m = std::max(below_m, -out.smooth_surface.V(v, 2));
        out.smooth_surface.V(v, 2) = 0;
        ++pressed;
      }
    if (pressed > 0)
      out.warnings.push_back(std::to_string(pressed) +
                             " skin surface vertices lay below the ground (up to " +
                             fmt(1e3 * below_m, 2) + " mm) and were pressed onto it (flat soles)");
    if (out.surface_relax.relaxed_vertices > 0)
      out.warnings.push_back(std::to_string(out.surface_relax.relaxed_vertices) +
                             " vertices of the remeshed body surface were relaxed (moved by up to " +
                             fmt(1e3 * out.surface_relax.max_move_m, 2) +
                             " mm) where no inward offset direction existed");
    if (out.surface_relax.invisible_final > 0)
      out.warnings.push_back(std::to_string(out.surface_relax.invisible_final) +
                             " vertices of the body surface still have no inward offset direction");
    // Feet too round or too small for five sole patches get a flat, refined sole.
    if (cut_soles) {
      out.flat_soles = makeFlatSoles(out.smooth_surface, robot, sole_options);
      for (const std::string& l : out.flat_soles.lines()) out.warnings.push_back(l);
    }
    // The thin-part clamp samples the distance to the surface the shell is built on.
    body_distance = std::make_shared<mesh::MeshDistance>(out.smooth_surface);
  }
  const mesh::MeshReport rep = mesh::checkMesh(out.smooth_surface);
  if (!rep.watertight())
    throwNumerical("design: the skin's outer surface of robot '" + robot.name +
                   "' is not watertight after remeshing (" + std::to_string(rep.boundary_edges) +
                   " boundary edges, " + std::to_string(rep.nonmanifold_edges) +
                   " non-manifold edges)");
}

/// Replaces the links' box-estimate masses by the parts' mass properties, and the payload
/// (the balance to the declared weight, carried in the torso) by what is left after the
/// parts and the skin shell.
void applyPartMasses(DesignedRobot& d) {
  RobotSpec& r = d.robot;
  double skeleton = 0;
  for (size_t i = 0; i < r.links.size(); ++i) {
    SkeletonLink& l = r.links[i];
    const LinkMassProperties& m = d.links[i].mass;
    l.mass_kg = m.total.mass_kg;
    l.p_WCom = m.total.p_WCom;
    l.I_Com_W = m.total.I_Com_W;
    l.printed_mass_kg = m.printed.mass_kg + m.bracing.mass_kg;
    l.motor_mass_kg = m.motors.mass_kg;
    l.payload_mass_kg = 0;
    skeleton += m.total.mass_kg;
  }
  d.skeleton_mass_kg = skeleton;
  d.skin_mass_kg = d.shell.quality.mass_kg;
  const double payload = r.total_mass_kg - skeleton - d.skin_mass_kg;
  if (payload < 0) {
    d.warnings.push_back("the parts (" + fmt(skeleton) + " kg) and the skin (" +
                         fmt(d.skin_mass_kg) + " kg) weigh more than the declared total of " +
                         fmt(r.total_mass_kg) + " kg ([mass] total_kg); no payload is added");
    d.payload_kg = 0;
  } else if (payload > 0) {
    // The payload (controller board, battery) as a box at the torso centre, 60 % of its size.
    SkeletonLink& t = r.links[0];
    MassProperties torso;
    torso.mass_kg = t.mass_kg;
    torso.p_WCom = t.p_WCom;
    torso.I_Com_W = t.I_Com_W;
    const double lx = 0.6 * t.length_m, ly = 0.6 * t.width_m, lz = 0.6 * t.height_m;
    const MassProperties box =
        boxMassProperties(payload, Vec3(lx, ly, lz), Mat3::Identity(), t.midW());
    const MassProperties sum = combineMassProperties(torso, box);
    t.mass_kg = sum.mass_kg;
    t.p_WCom = sum.p_WCom;
    t.I_Com_W = sum.I_Com_W;
    t.payload_mass_kg = payload;
    d.payload_kg = payload;
  }
  d.weight_kg = skeleton + d.skin_mass_kg + d.payload_kg;
}

/// The hollow eroded by about `depth_m` (`inner` = skinInnerSolid(shell), the hollow before
/// erosion): the shell's inner surface moved further along each
/// prism column (outer -> inner vertex), the directions the shell builder smoothed and
/// fanned so that columns do not cross. Where that self-intersects (columns converging in
/// thin parts) smaller depths down to `min_depth_m` are tried; empty if none works.
/// Only inner vertices inside [lo, hi] (m, world) move, so that a crossing far from the part
/// being trimmed (a thin tail tip) does not stop the erosion near it.
TriMesh erodedHollow(const SkinShell& shell, const TriMesh& inner, double depth_m,
                     double min_depth_m, const Vec3& lo, const Vec3& hi) {
  // A column tilted against the inner surface (fanned at a fold's grooves) moves the surface
  // by only depth x cos(tilt) along its normal: lengthen the move by 1 / cos (at most 3x).
  MatX3 normal = MatX3::Zero(inner.numVertices(), 3);
  for (int f = 0; f < inner.numFaces(); ++f) {
    const Vec3 a = inner.V.row(inner.F(f, 0)), b = inner.V.row(inner.F(f, 1)),
               c = inner.V.row(inner.F(f, 2));
    const Vec3 n = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) normal.row(inner.F(f, k)) += n.transpose();
  }
  for (const double dd : {depth_m, 0.5 * (depth_m + min_depth_m), min_depth_m}) {
    SkinShell deeper = shell;
    for (int k = 0; k < deeper.surface_vertices; ++k) {
      const int vi = deeper.innerVertex(k);
      const Vec3 p = deeper.tets.V.row(vi).transpose();
      if ((p.array() < lo.array()).any() || (p.array() > hi.array()).any()) continue;
      const Vec3 dir = (deeper.tets.V.row(vi) - deeper.tets.V.row(k)).transpose();
      if (!(dir.norm() > 0)) continue;
      const Vec3 u = dir.normalized();
      const double nn = normal.row(k).norm();
      const double cosine = nn > 0 ? std::abs(u.dot(normal.row(k).transpose()) / nn) : 1.0;
      deeper.tets.V.row(vi) += (dd / std::max(cosine, 1.0 / 3.0)) * u.transpose();
    }
    TriMesh eroded = skinInnerSolid(deeper);
    if (!mesh::selfIntersects(eroded)) return eroded;
    log::warn("eroded hollow: moving the inner surface by " + fmt(1e3 * dd, 2) +
              " mm makes it self-intersect");
  }
  return {};
}

/// Printed parts that come closer to the skin than `clearance_m` are trimmed to the hollow
/// eroded by the clearance plus a margin for the polygonal offset (1 mm, then 2 mm for parts
/// still too close), so printed parts keep the clearance; their bays stay where they are.
/// Servos are purchased parts and are not trimmed: one that does not fit shows in the
/// clearance report.
void fitPartsToHollow(DesignedRobot& d, const TriMesh& hollow, double clearance_m,
                      double spacing_m) {
  for (int round = 1; round <= 2; ++round) {
    std::vector<NamedPart> probe;
    for (const auto& l : d.links)
      probe.push_back({l.part.link_name, l.part.link_name, l.part.mesh_W});
    const ClearanceReport now = skeletonClearance(hollow, probe, clearance_m, spacing_m);
    if (now.ok()) return;
    const double depth = clearance_m + 0.001 * round;
    for (size_t i = 0; i < d.links.size(); ++i) {
      if (now.parts[i].min_clearance_m >= clearance_m) continue;
      LinkPart& part = d.links[i].part;
      // The hollow eroded around this part only (its box grown by 2 cm).
      const Vec3 lo = part.mesh_W.V.colwise().minCoeff().transpose() - Vec3::Constant(0.02);
      const Vec3 hi = part.mesh_W.V.colwise().maxCoeff().transpose() + Vec3::Constant(0.02);
      const TriMesh eroded = erodedHollow(d.shell, hollow, depth, clearance_m + 0.00025, lo, hi);
      if (eroded.numFaces() == 0) {
        d.warnings.push_back("the skin's hollow could not be eroded by " + fmt(1e3 * depth, 1) +
                             " mm around '" + part.link_name + "'; the part is not trimmed");
        continue;
      }
      TriMesh trimmed = mesh::meshIntersection(part.mesh_W, eroded);
      if (trimmed.numFaces() == 0) {
        d.warnings.push_back("printed part '" + part.link_name +
                             "' lies entirely outside the skin's hollow; not trimmed");
        continue;
      }
      mesh::cleanRoundedBoolean(trimmed);  // needles from rounding the exact intersection
      const double v0 = part.volume_m3;
      part.mesh_W = std::move(trimmed);
      part.mesh_L = part.mesh_W;
      part.mesh_L.V.rowwise() -= d.robot.links[i].p_WJ.transpose();
      part.volume_m3 = mesh::checkMesh(part.mesh_W).signed_volume_m3;
      d.trimmed_parts.push_back({part.link_name, v0 - part.volume_m3});
    }
  }
}

}  // namespace

DesignedRobot designRobot(const RobotSpec& robot, const DesignOptions& opt) {
  const int skin_vertices =
      opt.skin_vertices > 0 ? opt.skin_vertices : robot.skin.tet_mesh_vertices;
  if (skin_vertices < 200 || skin_vertices > 500000)
    throwBadInput("design: skin vertices must be in [200, 500000], got " +
                  std::to_string(skin_vertices));
  const double clearance = opt.clearance_m.value_or(robot.design_clearance_m);
  if (!(clearance >= 0)) throwBadInput("design: the clearance must be >= 0 m");
  if (robot.body_mesh.numFaces() == 0)
    throwBadInput("design: robot '" + robot.name + "' has no body mesh loaded");

  DesignedRobot d;
  d.robot = robot;

  if (opt.skeletal_line) {
    ScopedStage st(d.times, "skeletal_line");
    d.skeletal_line = extractSkeletalLine(robot.body_mesh);
  }

  std::unique_ptr<BodyShape> shape;
  std::shared_ptr<mesh::MeshDistance> body_distance;
  {
    ScopedStage st(d.times, "surface");
    buildOuterSurface(robot, skin_vertices / 2, opt.cut_soles, opt.soles, d, shape, body_distance);
  }

  SkinBody body;
  {
    ScopedStage st(d.times, "folding");
    if (!robot.skin.folding_regions.empty()) {
      d.outer_surface =
          applyFoldingRegions(d.smooth_surface, robot, robot.skin.folding_regions, &d.folding);
    } else {
      d.outer_surface = d.smooth_surface;
    }
    if (shape) {
      body = robot.skin.folding_regions.empty()
                 ? skinBodyFromShape(shape->shape, robot.skin)
                 : foldedSkinBody(shape->shape, robot, d.outer_surface, d.folding);
    } else {
      body.field = [body_distance](const Vec3& p) { return body_distance->signedDistance(p); };
      if (!robot.skin.folding_regions.empty()) {
        body.skip_medial_clamp.assign(static_cast<size_t>(d.outer_surface.numVertices()), 0);
        for (const auto& j : d.folding.joints)
          for (int v : j.vertices) body.skip_medial_clamp[static_cast<size_t>(v)] = 1;
      }
    }
  }

  {
    ScopedStage st(d.times, "skin_shell");
    d.shell = buildSkinShell(d.outer_surface, body, robot.skin, robot.foot_zone_height_m);
    if (!robot.skin.folding_regions.empty()) measureFoldingShell(d.shell, d.folding);
  }

  {
    ScopedStage st(d.times, "glue");
    d.glue = findGlueVertices(d.shell, robot, opt.glue);
    for (int l : d.glue.buried_links)
      d.warnings.push_back("link '" + robot.links[static_cast<size_t>(l)].name +
                           "' lies inside the skin's hollow, away from the skin: it carries no "
                           "skin (no glue vertices, no bracing unit)");
    d.skinning = nearestLinkPerVertex(d.shell.tets.V, robot);
    // A skin too coarse for 5 patches per foot still simulates (every foot-zone vertex is a
    // contact candidate); the stages that need the patches (the motion stage's contact
    // groups) say so when they find none.
    try {
      d.soles = findSolePatches(d.outer_surface, robot, opt.soles.patches);
    } catch (const Error& e) {
      d.warnings.push_back(std::string("no sole patches at this skin resolution: ") + e.what());
    }
  }

  TriMesh hollow;
  {
    ScopedStage st(d.times, "parts");
    hollow = skinInnerSolid(d.shell);
    const std::vector<LinkPart> parts = buildLinkParts(robot, opt.parts);
    d.links.resize(robot.links.size());
    std::vector<std::vector<Vec3>> glue_points(robot.links.size());
    for (const auto& g : d.glue.vertices)
      glue_points[static_cast<size_t>(g.link)].emplace_back(d.shell.tets.V.row(g.skin_vertex));
    for (size_t i = 0; i < robot.links.size(); ++i) d.links[i].part = parts[i];
    fitPartsToHollow(d, hollow, clearance, opt.clearance_spacing_m);
    for (size_t i = 0; i < robot.links.size(); ++i) {
      if (glue_points[i].empty()) continue;
      // Exact booleans can still leave a zero-area face after rounding; a slightly different
      // bounding cylinder (one more segment, 0.5 mm more margin) avoids the coincidence.
      BracingOptions bo = opt.bracing;
      for (int attempt = 0; attempt < 2 && !d.links[i].bracing; ++attempt) {
        try {
          d.links[i].bracing =
              buildBracingUnit(robot, static_cast<int>(i), d.links[i].part, hollow, glue_points[i],
                               opt.glue.band_start, opt.glue.band_end, bo);
        } catch (const Error& e) {
          if (attempt == 1)
            d.warnings.push_back("no bracing unit for link '" + robot.links[i].name +
                                 "' (its mass is missing from the link): " + e.what());
          bo.cylinder_segments += 1;
          bo.radial_margin_m += 0.0005;
        }
      }
    }
  }

  {
    ScopedStage st(d.times, "mass");
    const LinkMassOptions mo = linkMassOptionsFor(robot, opt.parts);
    for (size_t i = 0; i < robot.links.size(); ++i) {
      const BracingUnit* b = d.links[i].bracing ? &*d.links[i].bracing : nullptr;
      d.links[i].mass = computeLinkMass(robot.links[i], d.links[i].part, b, robot.motor, mo);
    }
    applyPartMasses(d);
    std::vector<LinkPart> parts;
    std::vector<BracingUnit> bracings;
    for (const auto& l : d.links) {
      parts.push_back(l.part);
      if (l.bracing) bracings.push_back(*l.bracing);
    }
    d.bom = buildBillOfMaterials(d.robot, parts, bracings, mo);
  }

  {
    ScopedStage st(d.times, "clearance");
    std::vector<NamedPart> parts;
    for (size_t i = 0; i < robot.links.size(); ++i) {
      const auto& l = d.links[i];
      parts.push_back({l.part.link_name, l.part.link_name, l.part.mesh_W});
      for (const auto& bay : l.part.bays)
        parts.push_back({bay.joint_name + " servo", l.part.link_name, bay.servo.mesh()});
    }
    d.clearance = skeletonClearance(hollow, parts, clearance, opt.clearance_spacing_m);
    if (!d.clearance.ok()) {
      const auto& w = d.clearance.parts[static_cast<size_t>(d.clearance.worst_part)];
      d.warnings.push_back("skeleton clearance " + fmt(1e3 * d.clearance.min_clearance_m, 1) +
                           " mm < required " + fmt(1e3 * clearance, 1) + " mm at '" + w.name +
                           "' near (" + fmt(w.p_W.x()) + ", " + fmt(w.p_W.y()) + ", " +
                           fmt(w.p_W.z()) + ") m");
    }
  }

  if (opt.fabrication) {
    {
      ScopedStage st(d.times, "pieces");
      d.pieces = fabrication::splitSkinPieces(d.shell, robot);
    }
    ScopedStage st(d.times, "molds");
    for (const auto& p : d.pieces) d.molds.push_back(fabrication::buildSkinMold(p));
  }
  return d;
}

}  // namespace skinbot::design
