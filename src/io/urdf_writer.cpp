#include "io/urdf_writer.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/text.h"
#include "physics/multibody/validate_model.h"

namespace skinbot::io {
namespace {

using physics::multibody::Link;
using physics::multibody::Model;

std::string num(double x) {
  if (x == 0.0) x = 0.0;  // print -0 as 0
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", x);
  return buf;
}

std::string vec(const Vec3& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

std::string sanitize(const std::string& name) {
  std::string out;
  out.reserve(name.size() + 1);
  for (const char c : name) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    out += ok ? c : '_';
  }
  if (!out.empty() && out[0] >= '0' && out[0] <= '9') out.insert(out.begin(), '_');
  return out;
}

// Roll-pitch-yaw of R = Rz(yaw) Ry(pitch) Rx(roll). Yaw comes from the first column; roll and
// pitch from R' = Rz(-yaw) R = Ry(pitch) Rx(roll), whose entries give both angles through
// well-conditioned atan2 pairs (so the round trip stays at round-off even at pitch = +-pi/2,
// where any yaw is valid and atan2 picks one).
Vec3 rollPitchYaw(const Mat3& R) {
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  Mat3 Rz_inv;
  Rz_inv << cy, sy, 0.0, -sy, cy, 0.0, 0.0, 0.0, 1.0;
  const Mat3 Rp = Rz_inv * R;  // [[cp, sp sr, sp cr], [0, cr, -sr], [-sp, cp sr, cp cr]]
  const double pitch = std::atan2(-Rp(2, 0), Rp(0, 0));
  const double roll = std::atan2(-Rp(1, 2), Rp(1, 1));
  return Vec3(roll, pitch, yaw);
}

void checkUnique(std::map<std::string, int>& seen, const std::string& name, int link,
                 const Model& model, const char* what) {
  const auto [it, inserted] = seen.emplace(name, link);
  if (!inserted) {
    throwBadInput("toUrdf: " + std::string(what) + " names of links " + std::to_string(it->second) +
                  " '" + model.links[it->second].name + "' and " + std::to_string(link) + " '" +
                  model.links[link].name + "' both become '" + name +
                  "' after sanitising (URDF names must be unique)");
  }
}

void checkGeometry(const Model& model, const UrdfGeometry& g) {
  const auto n = static_cast<size_t>(model.numLinks());
  if (!g.visuals.empty() && g.visuals.size() != n)
    throwBadInput("toUrdf: geometry.visuals has " + std::to_string(g.visuals.size()) +
                  " lists, expected one per link (" + std::to_string(n) + ")");
  if (!g.collisions.empty() && g.collisions.size() != n)
    throwBadInput("toUrdf: geometry.collisions has " + std::to_string(g.collisions.size()) +
                  " lists, expected one per link (" + std::to_string(n) + ")");
  for (size_t k = 0; k < g.visuals.size(); ++k)
    for (const UrdfMesh& v : g.visuals[k]) {
      if (v.filename.empty())
        throwBadInput("toUrdf: a visual mesh of link " + std::to_string(k) + " '" +
                      model.links[k].name + "' has an empty filename");
      bool declared = false;
      for (const auto& m : g.materials) declared = declared || m.name == v.material;
      if (!declared)
        throwBadInput("toUrdf: visual '" + v.filename + "' of link '" + model.links[k].name +
                      "' uses material '" + v.material + "', which is not in geometry.materials");
    }
  for (size_t k = 0; k < g.collisions.size(); ++k)
    for (const UrdfBox& b : g.collisions[k])
      if (!(b.size_m.minCoeff() > 0) || !b.size_m.allFinite())
        throwBadInput("toUrdf: a collision box of link " + std::to_string(k) + " '" +
                      model.links[k].name + "' has size_m " + vec(b.size_m) +
                      " (m), expected every edge > 0");
}

}  // namespace

std::string toUrdf(const Model& model, const std::string& robot_name,
                   const UrdfGeometry& geometry) {
  physics::multibody::validateModel(model);
  const int n = model.numLinks();
  std::vector<std::string> link_names(n), joint_names(n);
  std::map<std::string, int> seen_links, seen_joints;
  for (int k = 0; k < n; ++k) {
    const Link& l = model.links[k];
    link_names[k] = l.name.empty() ? "link" + std::to_string(k) : sanitize(l.name);
    checkUnique(seen_links, link_names[k], k, model, "link");
  }
  for (int k = 1; k < n; ++k) {
    const Link& l = model.links[k];
    joint_names[k] = l.joint_name.empty() ? link_names[k] + "_joint" : sanitize(l.joint_name);
    checkUnique(seen_joints, joint_names[k], k, model, "joint");
  }
  checkGeometry(model, geometry);
  std::string robot = sanitize(robot_name);
  if (robot.empty()) robot = "robot";

  std::string s;
  s += "<?xml version=\"1.0\"?>\n";
  s += "<!-- written by skinbot; root link '" + link_names[0] + "' has no parent joint: " +
       (model.floating_base ? "floating base (the loader adds the free joint)"
                            : "fixed base (the root is the world-fixed base link)") +
       "; SI units, angles in radians -->\n";
  s += "<robot name=\"" + robot + "\">\n";
  for (const UrdfMaterial& m : geometry.materials)
    s += "  <material name=\"" + xmlEscape(m.name) + "\"><color rgba=\"" + vec(m.rgb) +
         " 1\"/></material>\n";
  for (int k = 0; k < n; ++k) {
    const Link& l = model.links[k];
    const Mat3 I = 0.5 * (l.I_Com_L + l.I_Com_L.transpose());
    s += "  <link name=\"" + link_names[k] + "\">\n";
    s += "    <inertial>\n";
    s += "      <origin xyz=\"" + vec(l.p_LCom) + "\" rpy=\"0 0 0\"/>\n";
    s += "      <mass value=\"" + num(l.mass_kg) + "\"/>\n";
    s += "      <inertia ixx=\"" + num(I(0, 0)) + "\" ixy=\"" + num(I(0, 1)) + "\" ixz=\"" +
         num(I(0, 2)) + "\" iyy=\"" + num(I(1, 1)) + "\" iyz=\"" + num(I(1, 2)) + "\" izz=\"" +
         num(I(2, 2)) + "\"/>\n";
    s += "    </inertial>\n";
    if (!geometry.visuals.empty())
      for (const UrdfMesh& v : geometry.visuals[static_cast<size_t>(k)]) {
        s += "    <visual>\n";
        s += "      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n";
        s += "      <geometry><mesh filename=\"" + xmlEscape(v.filename) + "\"/></geometry>\n";
        s += "      <material name=\"" + xmlEscape(v.material) + "\"/>\n";
        s += "    </visual>\n";
      }
    if (!geometry.collisions.empty())
      for (const UrdfBox& b : geometry.collisions[static_cast<size_t>(k)]) {
        s += "    <collision>\n";
        s += "      <origin xyz=\"" + vec(b.p_LB) + "\" rpy=\"" + vec(rollPitchYaw(b.R_LB)) +
             "\"/>\n";
        s += "      <geometry><box size=\"" + vec(b.size_m) + "\"/></geometry>\n";
        s += "    </collision>\n";
      }
    s += "  </link>\n";
  }
  for (int k = 1; k < n; ++k) {
    const Link& l = model.links[k];
    const double effort = l.torque_limit_nm > 0 ? l.torque_limit_nm : 1e-6;
    s += "  <joint name=\"" + joint_names[k] + "\" type=\"revolute\">\n";
    s += "    <parent link=\"" + link_names[l.parent] + "\"/>\n";
    s += "    <child link=\"" + link_names[k] + "\"/>\n";
    s += "    <origin xyz=\"" + vec(l.p_PJ) + "\" rpy=\"" + vec(rollPitchYaw(l.R_PJ)) + "\"/>\n";
    s += "    <axis xyz=\"" + vec(l.axis_J) + "\"/>\n";
    s += "    <limit lower=\"" + num(l.lower_rad) + "\" upper=\"" + num(l.upper_rad) +
         "\" effort=\"" + num(effort) + "\" velocity=\"" + num(l.velocity_limit_rps) + "\"/>\n";
    s += "    <dynamics damping=\"" + num(l.damping_nms) + "\" friction=\"0\"/>\n";
    s += "  </joint>\n";
  }
  if (!geometry.mujoco_meshdir.empty()) {
    // MuJoCo's URDF import keeps visual geoms and finds the meshes only when told, and
    // would fuse the parentless root (no joint to the world) into the world body, its
    // geometry and mass with it.
    s += "  <mujoco>\n";
    s += "    <compiler discardvisual=\"false\" fusestatic=\"false\" meshdir=\"" +
         xmlEscape(geometry.mujoco_meshdir) + "\"/>\n";
    s += "  </mujoco>\n";
  }
  s += "</robot>\n";
  return s;
}

}  // namespace skinbot::io
