#include "design/urdf_geometry.h"

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"

namespace skinbot::design {
namespace {

void checkFileName(const std::string& name, const char* what) {
  if (name.empty() || name.find_first_of("/\\:") != std::string::npos || name == "." ||
      name == "..")
    throwBadInput(std::string("urdfGeometry: ") + what + " '" + name +
                  "' is not a plain file name");
}

/// An oriented box (world at rest) as a collision box of the link whose frame origin is p_WJ.
io::UrdfBox boxInLink(const OrientedBox& b, const Vec3& p_WJ) {
  io::UrdfBox out;
  out.p_LB = b.frame.p_WF - p_WJ;
  out.R_LB = b.frame.R_WF;
  out.size_m = b.size_m;
  return out;
}

/// The axis-aligned (link axes) bounding box of a mesh in the link frame.
io::UrdfBox boundingBox(const TriMesh& m_L) {
  const Vec3 lo = m_L.V.colwise().minCoeff().transpose();
  const Vec3 hi = m_L.V.colwise().maxCoeff().transpose();
  io::UrdfBox out;
  out.p_LB = 0.5 * (lo + hi);
  // A flat unit would give a zero edge: keep every edge at least 0.1 mm.
  out.size_m = (hi - lo).cwiseMax(1e-4);
  return out;
}

}  // namespace

io::UrdfGeometry urdfGeometry(const RobotSpec& robot, const std::vector<LinkPart>& parts,
                              const std::vector<BracingUnit>& bracings, const std::string& mesh_dir,
                              std::vector<UrdfMeshFile>* files) {
  const size_t n = robot.links.size();
  if (parts.size() != n)
    throwBadInput("urdfGeometry: " + std::to_string(parts.size()) + " parts for " +
                  std::to_string(n) + " links, expected one per link");
  io::UrdfGeometry g;
  g.visuals.resize(n);
  g.collisions.resize(n);
  g.materials = {{"printed", Vec3(0.92, 0.92, 0.88)},
                 {"bracing", Vec3(0.55, 0.75, 0.95)},
                 {"servo", Vec3(0.12, 0.12, 0.14)}};
  g.mujoco_meshdir = mesh_dir;
  const std::string prefix = mesh_dir.empty() ? "" : mesh_dir + "/";
  auto add = [&](int link, const std::string& stem, const TriMesh& m_L, const char* material) {
    checkFileName(stem, "mesh name");
    const std::string rel = prefix + stem + ".stl";
    g.visuals[static_cast<size_t>(link)].push_back({rel, material});
    if (files) files->push_back({link, rel, m_L});
  };
  for (size_t k = 0; k < n; ++k) {
    const LinkPart& p = parts[k];
    if (p.link != static_cast<int>(k))
      throwBadInput("urdfGeometry: part " + std::to_string(k) + " is of link " +
                    std::to_string(p.link) + ", expected the parts in link order");
    const Vec3& p_WJ = robot.links[k].p_WJ;
    const int link = static_cast<int>(k);
    add(link, robot.links[k].name, p.mesh_L, "printed");
    auto& boxes = g.collisions[k];
    boxes.push_back(boxInLink(p.beam, p_WJ));
    for (const MotorBay& b : p.bays) {
      boxes.push_back(boxInLink(b.housing, p_WJ));
      boxes.push_back(boxInLink(b.servo, p_WJ));
      TriMesh servo_L = b.servo.mesh();
      servo_L.V.rowwise() -= p_WJ.transpose();
      add(link, "servo_" + b.joint_name, servo_L, "servo");
    }
  }
  for (const BracingUnit& b : bracings) {
    if (b.mesh_L.numFaces() == 0) continue;
    if (b.link < 0 || b.link >= static_cast<int>(n))
      throwBadInput("urdfGeometry: bracing unit '" + b.link_name + "' names link " +
                    std::to_string(b.link) + ", expected 0.." + std::to_string(n - 1));
    add(b.link, robot.links[static_cast<size_t>(b.link)].name + "_bracing", b.mesh_L, "bracing");
    g.collisions[static_cast<size_t>(b.link)].push_back(boundingBox(b.mesh_L));
  }
  return g;
}

void writeRobotUrdf(const RobotSpec& robot, const std::vector<LinkPart>& parts,
                    const std::vector<BracingUnit>& bracings,
                    const std::filesystem::path& urdf_file) {
  std::vector<UrdfMeshFile> files;
  const io::UrdfGeometry g = urdfGeometry(robot, parts, bracings, "meshes", &files);
  const std::string urdf = io::toUrdf(toMultibodyModel(robot), robot.name, g);
  const std::filesystem::path dir = urdf_file.parent_path();
  for (const UrdfMeshFile& f : files)
    io::writeFileAtomic(dir / f.relative_path,
                        io::meshToBinaryStl(f.mesh_L, "skinbot " + f.relative_path));
  io::writeFileAtomic(urdf_file, urdf);
}

std::filesystem::path writeRobotUrdf(const DesignedRobot& d,
                                     const std::filesystem::path& robot_dir) {
  std::vector<LinkPart> parts;
  std::vector<BracingUnit> bracings;
  for (const DesignedLink& l : d.links) {
    parts.push_back(l.part);
    if (l.bracing) bracings.push_back(*l.bracing);
  }
  const std::filesystem::path path = robot_dir / (d.robot.name + ".urdf");
  writeRobotUrdf(d.robot, parts, bracings, path);
  return path;
}

}  // namespace skinbot::design
