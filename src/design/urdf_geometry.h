#pragma once
/// The robot's URDF with geometry, as RViz, MuJoCo or PyBullet show it: per link the printed
/// part, its bracing unit and the servos it houses as visual meshes (binary STL in the link
/// frame, paths relative to the URDF) and boxes that bound them as collision shapes.
#include <filesystem>
#include <string>
#include <vector>

#include "design/design_robot.h"
#include "design/parts/bracing_unit.h"
#include "design/parts/link_part.h"
#include "design/robot_spec.h"
#include "io/urdf_writer.h"
#include "mesh/tri_mesh.h"

namespace skinbot::design {

/// One mesh file of the URDF's geometry: its path relative to the URDF and the mesh
/// (m, in the link frame of robot.links[link]: world axes at rest, origin p_WJ).
struct UrdfMeshFile {
  int link = -1;
  std::string relative_path;  ///< e.g. "meshes/torso.stl", "meshes/servo_front_left_hip.stl"
  TriMesh mesh_L;
};

/// The geometry of the URDF of `robot` from its parts (one per link, buildLinkParts or
/// DesignedRobot::links) and bracing units (any number, each naming its link; empty meshes
/// are skipped). Per link:
///  - visuals: "<mesh_dir>/<link>.stl" (material "printed"), "<mesh_dir>/<link>_bracing.stl"
///    ("bracing") and "<mesh_dir>/servo_<joint>.stl" for every servo the link houses
///    ("servo"; the box of the MotorSpec size at the bay, MotorBay::servo);
///  - collisions: the part's beam box (LinkPart::beam), every housing and servo box (the part
///    is beam ∪ housings minus cuts, so these bound it), and the link-axis-aligned bounding
///    box of the bracing unit;
///  - mujoco_meshdir = mesh_dir.
/// `files` receives the meshes to write (same order as the visuals). Throws Error(kBadInput)
/// when parts are not one per link in link order, or a name is not a plain file name.
io::UrdfGeometry urdfGeometry(const RobotSpec& robot, const std::vector<LinkPart>& parts,
                              const std::vector<BracingUnit>& bracings, const std::string& mesh_dir,
                              std::vector<UrdfMeshFile>* files);

/// Writes `urdf_file` (io::toUrdf of toMultibodyModel(robot) with urdfGeometry) and its
/// meshes under `<urdf_file's folder>/meshes/` (binary STL, atomically). Throws as
/// urdfGeometry, and Error(kIo) when a file cannot be written.
void writeRobotUrdf(const RobotSpec& robot, const std::vector<LinkPart>& parts,
                    const std::vector<BracingUnit>& bracings,
                    const std::filesystem::path& urdf_file);

/// writeRobotUrdf of a designed robot into `<robot_dir>/<name>.urdf`: d.robot (the parts'
/// masses) with its printed parts and bracing units. Returns the URDF's path.
std::filesystem::path writeRobotUrdf(const DesignedRobot& d,
                                     const std::filesystem::path& robot_dir);

}  // namespace skinbot::design
