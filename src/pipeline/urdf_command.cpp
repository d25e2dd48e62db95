// skinbot urdf.
#include <cstdio>

#include "design/robot_spec.h"
#include "io/atomic_file.h"
#include "io/urdf_writer.h"
#include "pipeline/commands.h"

namespace skinbot::pipeline {

int urdfCommand(const UrdfArgs& args) {
  const auto file = design::resolveRobotFile(args.robot, std::filesystem::current_path());
  const design::RobotSpec robot = design::loadRobot(file);
  const std::string urdf = io::toUrdf(design::toMultibodyModel(robot), robot.name);
  if (args.out.empty())
    std::fputs(urdf.c_str(), stdout);
  else
    io::writeFileAtomic(args.out, urdf);
  return 0;
}

}  // namespace skinbot::pipeline
