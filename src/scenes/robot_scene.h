#pragma once
/// Scenes of a robot for the renderer: translucent body skin over the skeleton.
#include <memory>

#include "design/robot_spec.h"
#include "report/render/scene.h"

namespace skinbot::scenes {

struct RobotSceneOptions {
  double skin_opacity = 0.38;  ///< [0, 1]; 1 hides the skeleton
  Vec3 skin_color = Vec3(0.86, 0.70, 0.58);
  Vec3 link_color = Vec3(0.34, 0.40, 0.50);
  Vec3 motor_color = Vec3(0.93, 0.58, 0.24);
  bool show_skeleton = true;
};

/// The robot in its rest pose: body mesh (shared, not copied) and one capsule per printed
/// link segment, a sphere per motor joint. Ground grid sized to the robot.
report::render::Scene restPoseScene(const design::RobotSpec& robot,
                                    std::shared_ptr<const TriMesh> body,
                                    const RobotSceneOptions& options = {});

}  // namespace skinbot::scenes
