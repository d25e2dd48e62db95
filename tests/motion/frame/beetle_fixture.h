#pragma once
// The beetle as the motion stage builds it (design::designRobot at a given skin resolution,
// design::toCoupledModel, the sole patches as contact groups, the rest configuration), and a
// plan that keeps every foot on the ground: for the frame-by-frame tests.
#include <filesystem>
#include <vector>

#include "design/design_robot.h"
#include "design/robot_spec.h"
#include "design/to_coupled_model.h"
#include "motion/gait_plan.h"

namespace skinbot::test {

struct Beetle {
  design::DesignedRobot design;
  physics::coupling::CoupledModel model;
  std::vector<physics::coupling::ContactGroup> groups;
  VecX q0;
};

/// The beetle with a skin of about `skin_vertices` vertices (skeletal line and fabrication off).
inline Beetle buildBeetle(int skin_vertices) {
  Beetle out;
  const design::RobotSpec r = design::loadRobot(std::filesystem::path(SKINBOT_SOURCE_DIR) /
                                                "robots" / "beetle" / "robot.toml");
  design::DesignOptions o;
  o.skin_vertices = skin_vertices;
  o.skeletal_line = false;
  o.fabrication = false;
  out.design = design::designRobot(r, o);
  out.model = design::toCoupledModel(out.design);
  out.groups = design::soleContactGroups(out.design, out.model.skin.vertex_mass_kg);
  out.q0 = design::restConfiguration(out.design.robot);
  return out;
}

/// All feet (one per sole-patch foot, in link order) standing for `frames` frames of dt.
inline motion::GaitPlan standingPlan(const design::DesignedRobot& d, int frames, double dt) {
  motion::GaitPlan plan;
  plan.gait = "stand";
  plan.timestep_s = dt;
  plan.frames = frames;
  for (const auto& s : d.soles) {
    bool known = false;
    for (const auto& f : plan.feet) known = known || f.foot_link == s.foot_link;
    if (known) continue;
    motion::FootPlan f;
    f.leg = s.leg;
    f.foot_link = s.foot_link;
    f.stance.assign(static_cast<size_t>(frames), 1);
    f.p_WSole.assign(static_cast<size_t>(frames), Vec3(s.p_WC.x(), s.p_WC.y(), 0));
    plan.feet.push_back(f);
  }
  return plan;
}

}  // namespace skinbot::test
