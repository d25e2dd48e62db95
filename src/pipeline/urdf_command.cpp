// skinbot urdf.
#include <cstdio>

#include "design/parts/link_part.h"
#include "design/robot_spec.h"
#include "design/urdf_geometry.h"
#include "io/urdf_writer.h"
#include "pipeline/commands.h"

namespace skinbot::pipeline {

int urdfCommand(const UrdfArgs& args) {
  const auto file = design::resolveRobotFile(args.robot, std::filesystem::current_path());
  const design::RobotSpec robot = design::loadRobot(file);
  if (args.out.empty()) {
    // No folder for meshes: the skeleton alone (masses, inertias, joints).
    std::fputs(io::toUrdf(design::toMultibodyModel(robot), robot.name).c_str(), stdout);
    return 0;
  }
  // The printed parts as built before any skin exists (untrimmed, no bracing units; the
  // design directory's URDF has the designed ones) and the servos, in meshes/ beside the file.
  design::writeRobotUrdf(robot, design::buildLinkParts(robot), {}, args.out);
  return 0;
}

}  // namespace skinbot::pipeline
