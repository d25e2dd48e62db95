#include "scenes/robot_scene.h"

#include <algorithm>
#include <cmath>

namespace skinbot::scenes {

namespace render = report::render;

render::Scene restPoseScene(const design::RobotSpec& robot, std::shared_ptr<const TriMesh> body,
                            const RobotSceneOptions& opt) {
  render::Scene scene;
  const Vec3 lo = body->V.colwise().minCoeff().transpose();
  const Vec3 hi = body->V.colwise().maxCoeff().transpose();
  const double size = (hi - lo).maxCoeff();
  scene.ground.center_m = Vec2(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()));
  scene.ground.half_size_m = std::max(1.5 * size, 0.5);
  // Grid spacing: 5 cm for small robots, 10 cm above half a metre.
  scene.ground.spacing_m = size < 0.6 ? 0.05 : 0.1;

  render::SceneMesh skin;
  skin.mesh = std::move(body);
  skin.color = opt.skin_color;
  skin.opacity = opt.show_skeleton ? opt.skin_opacity : 1.0;
  scene.meshes.push_back(skin);

  if (opt.show_skeleton) {
    for (const design::SkeletonLink& l : robot.links) {
      render::Capsule c;
      c.p0_W = l.startW();
      c.p1_W = l.endW();
      c.radius_m = 0.5 * std::min(l.width_m, l.kind == "torso" ? l.height_m : l.width_m) *
                   (l.kind == "torso" ? 0.8 : 0.6);
      c.color = opt.link_color;
      scene.links.push_back(c);
      if (l.motor) {
        render::Sphere s;
        s.center_W = l.p_WJ;
        s.radius_m = 0.5 * robot.motor.size_m.minCoeff() * 1.1;
        s.color = opt.motor_color;
        scene.joints.push_back(s);
      }
    }
  }
  return scene;
}

}  // namespace skinbot::scenes
