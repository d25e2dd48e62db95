#include "design/parts/link_part.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "mesh/mesh_boolean.h"
#include "mesh/mesh_check.h"

namespace skinbot::design {
namespace {

void checkRange(double v, double lo, double hi, const char* field, bool open_lo = false) {
  if (!std::isfinite(v) || v < lo || v > hi || (open_lo && v <= lo))
    throwBadInput(std::string("LinkPartOptions.") + field + " = " + std::to_string(v) +
                  " is outside " + (open_lo ? "(" : "[") + std::to_string(lo) + ", " +
                  std::to_string(hi) + "]");
}

void validate(const LinkPartOptions& o) {
  checkRange(o.motor_clearance_m, 0, 0.005, "motor_clearance_m");
  checkRange(o.wall_m, 0, 0.02, "wall_m", true);
  checkRange(o.beam_wall_m, 0, 1.0, "beam_wall_m");
  checkRange(o.torso_wall_m, 0, 1.0, "torso_wall_m", true);
  checkRange(o.pilot_depth_m, 0, 0.1, "pilot_depth_m", true);
  checkRange(o.mount_hole_spacing_length_m, 0, 0.5, "mount_hole_spacing_length_m", true);
  checkRange(o.mount_hole_spacing_width_m, 0, 0.5, "mount_hole_spacing_width_m", true);
  checkRange(o.shaft_offset_m, 0, 0.5, "shaft_offset_m");
  if (o.hole_segments < 6) throwBadInput("LinkPartOptions.hole_segments must be >= 6");
}

/// Unit part of v perpendicular to unit a; zero if v is (nearly) parallel to a.
Vec3 perpendicular(const Vec3& v, const Vec3& a) {
  const Vec3 p = v - v.dot(a) * a;
  return p.norm() > 1e-6 ? Vec3(p.normalized()) : Vec3(Vec3::Zero());
}

/// The beam's box: length along the segment, square cross-section oriented by `side_W`
/// (the axis of the bays it carries, or its own joint axis); the torso: width along the
/// world-y direction, height along z.
OrientedBox beamBox(const SkeletonLink& l, const Vec3& side_W) {
  OrientedBox b;
  const Vec3 d = l.direction_W.normalized();
  if (l.kind == "torso") {
    b.frame = mesh::frameFromAxes(l.midW(), d, Vec3::UnitY());
    b.size_m = Vec3(l.length_m, l.width_m, l.height_m);
  } else {
    Vec3 s = perpendicular(side_W, d);
    if (s.isZero()) s = mesh::frameWithZAxis(Vec3::Zero(), d).R_WF.col(0);
    b.frame = mesh::frameFromAxes(l.midW(), d, s);
    b.size_m = Vec3(l.length_m, l.width_m, l.width_m);
  }
  return b;
}

}  // namespace

double pilotDiameterM(ScrewSize s) { return s == ScrewSize::kM2 ? 0.0016 : 0.0025; }
double screwMassKg(ScrewSize s) { return s == ScrewSize::kM2 ? 0.0003 : 0.0008; }
const char* screwName(ScrewSize s) { return s == ScrewSize::kM2 ? "M2" : "M3"; }

bool OrientedBox::contains(const Vec3& p_W, double margin_m) const {
  const Vec3 x = frame.R_WF.transpose() * (p_W - frame.p_WF);
  return (x.cwiseAbs().array() <= (0.5 * size_m).array() + margin_m).all();
}

TriMesh OrientedBox::mesh(double grow_m) const {
  return mesh::makeBox(size_m + Vec3::Constant(2 * grow_m), frame);
}

MotorBay motorBayFor(const RobotSpec& robot, int child_link, const LinkPartOptions& o) {
  const SkeletonLink& c = robot.links.at(static_cast<size_t>(child_link));
  if (c.parent < 0 || !c.motor)
    throwBadInput("motorBayFor: link '" + c.name + "' has no motor-driven joint");
  const SkeletonLink& p = robot.links[static_cast<size_t>(c.parent)];
  const Vec3 a = c.axis_W.normalized();
  Vec3 u = p.kind == "torso" ? perpendicular(-c.direction_W, a) : perpendicular(-p.direction_W, a);
  if (u.isZero()) u = perpendicular(p.kind == "torso" ? -p.direction_W : -c.direction_W, a);
  if (u.isZero()) u = mesh::frameWithZAxis(Vec3::Zero(), a).R_WF.col(0);
  const Vec3 w = a.cross(u);
  MotorBay b;
  b.child_link = child_link;
  b.joint_name = c.joint_name;
  b.p_WShaft = c.p_WJ;
  b.axis_W = a;
  const Vec3& s = robot.motor.size_m;  // length, width, height
  mesh::Frame fr;
  fr.R_WF.col(0) = u;
  fr.R_WF.col(1) = w;
  fr.R_WF.col(2) = a;
  fr.p_WF = c.p_WJ + o.shaft_offset_m * u;
  b.servo = {fr, s};
  const double cl = o.motor_clearance_m, wall = o.wall_m;
  const double hole_r = 0.5 * pilotDiameterM(o.screw);
  b.housing.frame = fr;
  b.housing.size_m =
      Vec3(std::max(s.x() + 2 * (cl + wall), o.mount_hole_spacing_length_m + 2 * (hole_r + wall)),
           std::max(s.y() + 2 * (cl + wall), o.mount_hole_spacing_width_m + 2 * (hole_r + wall)),
           s.z() + 2 * (cl + wall));
  // The cavity runs from below the servo (clearance) out through the +axis side, far enough
  // to leave the housing and the parent's beam.
  const double out = 2.0 * std::max({p.width_m, p.height_m, b.housing.size_m.maxCoeff()});
  b.cavity.frame = fr;
  b.cavity.frame.p_WF += 0.5 * out * a;
  b.cavity.size_m = Vec3(s.x() + 2 * cl, s.y() + 2 * cl, s.z() + 2 * cl + out);
  return b;
}

LinkPart buildLinkPart(const RobotSpec& robot, int link, const LinkPartOptions& o) {
  validate(o);
  if (link < 0 || link >= static_cast<int>(robot.links.size()))
    throwBadInput("buildLinkPart: link index " + std::to_string(link) + " out of range");
  const SkeletonLink& l = robot.links[static_cast<size_t>(link)];
  if (!(l.length_m > 0) || !(l.width_m > 0) || (l.kind == "torso" && !(l.height_m > 0)))
    throwBadInput("buildLinkPart: link '" + l.name + "' needs positive length and width");
  LinkPart part;
  part.link = link;
  part.link_name = l.name;
  for (size_t k = 0; k < robot.links.size(); ++k)
    if (robot.links[k].parent == link && robot.links[k].motor)
      part.bays.push_back(motorBayFor(robot, static_cast<int>(k), o));

  part.beam = beamBox(l, part.bays.empty() ? l.axis_W : part.bays.front().axis_W);
  std::vector<mesh::BooleanStep> steps;
  if (l.kind == "torso") {
    // An open tray: walls and floor torso_wall_m thick, open at the top (+z) for the payload.
    const double t = o.torso_wall_m;
    if (2 * t >= std::min({l.length_m, l.width_m, l.height_m}))
      throwBadInput("buildLinkPart: torso_wall_m too thick for link '" + l.name + "'");
    OrientedBox cav = part.beam;
    cav.size_m = Vec3(l.length_m - 2 * t, l.width_m - 2 * t, l.height_m);
    cav.frame.p_WF += cav.frame.R_WF.col(2) * t * (cav.frame.R_WF.col(2).z() >= 0 ? 1.0 : -1.0);
    part.cuts.push_back(cav);
    steps.push_back({mesh::BooleanOp::kDifference, cav.mesh(), l.name + " tray cavity"});
  } else if (o.beam_wall_m > 0) {
    const double t = o.beam_wall_m;
    if (2 * t >= std::min(l.width_m, l.length_m))
      throwBadInput("buildLinkPart: beam_wall_m too thick for link '" + l.name + "'");
    OrientedBox cav = part.beam;
    cav.size_m = part.beam.size_m - Vec3::Constant(2 * t);
    part.cuts.push_back(cav);
    steps.push_back({mesh::BooleanOp::kDifference, cav.mesh(), l.name + " beam cavity"});
  }
  for (const MotorBay& b : part.bays)
    steps.push_back({mesh::BooleanOp::kUnion, b.housing.mesh(), "housing of " + b.joint_name});
  if (l.kind == "torso") {
    // A housing inside the open tray, above its floor (hips well inside a large torso), would
    // float: a pillar carries it from the floor.
    auto aabb = [](const OrientedBox& bx, Vec3& lo, Vec3& hi) {
      const TriMesh m = bx.mesh();
      lo = m.V.colwise().minCoeff().transpose();
      hi = m.V.colwise().maxCoeff().transpose();
    };
    Vec3 tlo, thi;
    aabb(part.beam, tlo, thi);
    const double t = o.torso_wall_m, floor_top = tlo.z() + t;
    for (const MotorBay& b : part.bays) {
      Vec3 hlo, hhi;
      aabb(b.housing, hlo, hhi);
      const Vec3 plo(std::max(hlo.x(), tlo.x() + t) + 0.001, std::max(hlo.y(), tlo.y() + t) + 0.001,
                     tlo.z() + 0.5 * t);
      const Vec3 phi(std::min(hhi.x(), thi.x() - t) - 0.001, std::min(hhi.y(), thi.y() - t) - 0.001,
                     hlo.z() + 0.001);
      // Only a housing clear of the walls and above the floor floats.
      const bool clear_of_walls = hlo.x() > tlo.x() + t && hhi.x() < thi.x() - t &&
                                  hlo.y() > tlo.y() + t && hhi.y() < thi.y() - t;
      if (!clear_of_walls || hlo.z() <= floor_top || !(phi.x() > plo.x() && phi.y() > plo.y()))
        continue;
      OrientedBox pillar;
      pillar.frame.p_WF = 0.5 * (plo + phi);
      pillar.frame.R_WF = Mat3::Identity();
      pillar.size_m = phi - plo;
      steps.push_back({mesh::BooleanOp::kUnion, pillar.mesh(), "pillar of " + b.joint_name});
    }
  }
  const double d = pilotDiameterM(o.screw);
  for (size_t k = 0; k < part.bays.size(); ++k) {
    const MotorBay& b = part.bays[k];
    part.cuts.push_back(b.cavity);
    steps.push_back(
        {mesh::BooleanOp::kDifference, b.cavity.mesh(), "motor bay of " + b.joint_name});
    const Mat3& R = b.servo.frame.R_WF;
    const Vec3 top = b.servo.frame.p_WF + 0.5 * b.housing.size_m.z() * R.col(2);
    for (int i = 0; i < 4; ++i) {
      PilotHole h;
      h.p_W = top + ((i & 1) ? 0.5 : -0.5) * o.mount_hole_spacing_length_m * R.col(0) +
              ((i & 2) ? 0.5 : -0.5) * o.mount_hole_spacing_width_m * R.col(1);
      h.drill_W = -R.col(2);
      h.diameter_m = d;
      h.depth_m = o.pilot_depth_m;
      h.bay = static_cast<int>(k);
      // The drill starts 1 mm above the face so no cap is coplanar with it.
      const double len = o.pilot_depth_m + 0.001;
      steps.push_back({mesh::BooleanOp::kDifference,
                       mesh::makeCylinder(0.5 * d, len, o.hole_segments,
                                          mesh::frameWithZAxis(
                                              h.p_W + (0.5 * len - 0.001) * h.drill_W, h.drill_W)),
                       "pilot hole " + std::to_string(i) + " of " + b.joint_name});
      part.holes.push_back(h);
    }
  }
  part.mesh_W = mesh::applyBooleans(part.beam.mesh(), steps, "beam of link '" + l.name + "'");
  const mesh::MeshReport rep = mesh::checkMesh(part.mesh_W);
  if (!rep.watertight()) {
    std::string msg = "buildLinkPart: the part of link '" + l.name + "' is not watertight:";
    for (const std::string& p : rep.problems()) msg += " " + p + ";";
    throwNumerical(msg);
  }
  part.volume_m3 = rep.signed_volume_m3;
  part.mesh_L = mesh::translatedMesh(part.mesh_W, -l.p_WJ);
  return part;
}

std::vector<LinkPart> buildLinkParts(const RobotSpec& robot, const LinkPartOptions& o) {
  std::vector<LinkPart> parts;
  parts.reserve(robot.links.size());
  for (size_t k = 0; k < robot.links.size(); ++k)
    parts.push_back(buildLinkPart(robot, static_cast<int>(k), o));
  return parts;
}

}  // namespace skinbot::design
