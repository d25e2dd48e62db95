#include "design/body_shape.h"

#include <Eigen/Geometry>
#include <numbers>
#include <set>

#include "core/error.h"
#include "io/config.h"

namespace skinbot::design {
namespace fs = std::filesystem;
using io::ConfigSection;

namespace {
Mat3 rpyDeg(const Vec3& rpy) {
  constexpr double d = std::numbers::pi / 180.0;
  return (Eigen::AngleAxisd(rpy.z() * d, Vec3::UnitZ()) *
          Eigen::AngleAxisd(rpy.y() * d, Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x() * d, Vec3::UnitX()))
      .toRotationMatrix();
}
Mat3 mirrorRotation(const Mat3& R) {
  const Mat3 S = Vec3(1, -1, 1).asDiagonal();
  return S * R * S;
}
}  // namespace

BodyShape loadBodyShape(const fs::path& file, const RobotSpec& robot) {
  const io::ConfigDoc doc = io::loadToml(file);
  const ConfigSection root(doc);
  const ConfigSection s = root.section("shape");
  BodyShape out;
  out.shape.blend_radius_m = s.number("blend_radius_m", 0.0, 1.0, 0.01);
  out.meshing.cell_size_m = s.number("cell_size_m", 5e-4, 0.1, 0.005);
  out.meshing.smoothing_rounds = s.integer("smoothing_rounds", 0, 20, 3);
  // Flat soles: by default the shape is cut at the ground plane.
  if (s.boolean("flat_soles", true)) out.shape.floor_z_m = 0.0;
  const Vec3 origin(0, 0, robot.root_height_m);
  std::set<std::string> names;
  auto add = [&](mesh::Primitive p, const ConfigSection& c) {
    if (!names.insert(p.name).second) c.fail("name", "duplicate primitive name '" + p.name + "'");
    out.shape.primitives.push_back(std::move(p));
  };

  for (const ConfigSection& c : s.tables("ellipsoid", true)) {
    mesh::Primitive p;
    p.type = mesh::Primitive::Type::kEllipsoid;
    p.name = c.string("name");
    p.center = origin + c.vec3("center_m", -10, 10);
    p.radii = c.vec3("radii_m", 1e-4, 10);
    p.R = rpyDeg(c.vec3("rotation_deg", -360, 360, Vec3::Zero()));
    const bool mirror = c.boolean("mirror_y", false);
    c.finish();
    if (mirror) {
      mesh::Primitive m = p;
      m.name = p.name + "_mirror";
      m.center.y() = -m.center.y();
      m.R = mirrorRotation(p.R);
      add(p, c);
      add(m, c);
    } else {
      add(p, c);
    }
  }
  auto capsule = [&](const std::string& name, const Vec3& a, const Vec3& b, double ra, double rb) {
    mesh::Primitive p;
    p.type = mesh::Primitive::Type::kCapsule;
    p.name = name;
    p.a = a;
    p.b = b;
    p.radius_a = ra;
    p.radius_b = rb;
    return p;
  };
  for (const ConfigSection& c : s.tables("capsule", true)) {
    const std::string name = c.string("name");
    const Vec3 a = origin + c.vec3("a_m", -10, 10), b = origin + c.vec3("b_m", -10, 10);
    const double ra = c.number("radius_a_m", 1e-4, 10), rb = c.number("radius_b_m", 1e-4, 10, ra);
    const bool mirror = c.boolean("mirror_y", false);
    c.finish();
    add(capsule(name, a, b, ra, rb), c);
    if (mirror) {
      const Vec3 S(1, -1, 1);
      add(capsule(name + "_mirror", a.cwiseProduct(S), b.cwiseProduct(S), ra, rb), c);
    }
  }
  auto alongLink = [&](const ConfigSection& c, const SkeletonLink& l, const std::string& name) {
    const double ra = c.number("radius_a_m", 1e-4, 10), rb = c.number("radius_b_m", 1e-4, 10, ra);
    const double ea = c.number("extend_a_m", -1, 1, 0.0), eb = c.number("extend_b_m", -1, 1, 0.0);
    const Vec3 off = c.vec3("offset_m", -1, 1, Vec3::Zero());
    Vec3 o = off;
    if (!l.leg.empty() && l.leg.find("right") != std::string::npos) o.y() = -o.y();
    add(capsule(name, l.startW() - ea * l.direction_W + o, l.endW() + eb * l.direction_W + o, ra,
                rb),
        c);
  };
  for (const ConfigSection& c : s.tables("limb", true)) {
    const std::string leg_link = c.string("link");
    int found = 0;
    for (const SkeletonLink& l : robot.links) {
      if (l.kind != "leg" || l.name != l.leg + "_" + leg_link) continue;
      alongLink(c, l, l.name);
      ++found;
    }
    if (found == 0)
      c.fail("link",
             "no leg link named '" + leg_link + "' in template '" + robot.template_name + "'");
    c.finish();
  }
  for (const ConfigSection& c : s.tables("link", true)) {
    const std::string name = c.string("link");
    const int idx = robot.linkIndex(name);
    if (idx < 0) c.fail("link", "robot has no link named '" + name + "'");
    alongLink(c, robot.links[static_cast<size_t>(idx)], name);
    c.finish();
  }
  s.finish();
  root.finish();
  if (out.shape.primitives.empty()) throwBadInput(file.string() + ": shape has no primitives");
  for (const auto& reg : robot.skin.soft_regions)
    for (const auto& pn : reg.primitives)
      if (!names.count(pn))
        throwBadInput(robot.file.string() + ": skin soft region '" + reg.name +
                      "' names primitive '" + pn + "' which is not in " + file.string());
  return out;
}

}  // namespace skinbot::design
