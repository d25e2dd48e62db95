#include "pipeline/skinned_robot.h"

#include <utility>

#include "core/error.h"
#include "core/log.h"
#include "core/timer.h"

namespace skinbot::pipeline {

SkinnedRobotOptions skinnedRobotOptions(const Scenario& sc) {
  const SimulationWish& w = sc.simulation;
  SkinnedRobotOptions so;
  so.skin_vertices = w.skin_vertices;
  so.physics.youngs_modulus_pa = w.youngs_modulus_pa;
  so.physics.gravity = w.gravity;
  so.physics.contact = w.contact;
  so.physics.friction_mu = w.friction_mu;
  so.physics.timestep_s = sc.motion.timestep_s;
  so.physics.kp_nm_per_rad = w.kp_nm_per_rad;
  so.physics.kd_nms_per_rad = w.kd_nms_per_rad;
  so.physics.rayleigh_alpha_per_s = w.skin_damping_per_s;
  return so;
}

SkinnedRobot skinnedRobotFromDesign(design::DesignedRobot d,
                                    const design::CoupledModelOptions& physics) {
  const double t0 = nowSeconds();
  SkinnedRobot out;
  out.model = design::toCoupledModel(d, physics);
  out.q0 = design::restConfiguration(d.robot);
  out.sole_groups = design::soleContactGroups(d, out.model.skin.vertex_mass_kg);
  out.design = std::move(d);
  out.build_s = nowSeconds() - t0;
  return out;
}

SkinnedRobot buildSkinnedRobot(const design::RobotSpec& robot, const SkinnedRobotOptions& opt) {
  const double t0 = nowSeconds();
  design::DesignOptions dopt;
  dopt.skin_vertices = opt.skin_vertices;
  dopt.skeletal_line = false;
  dopt.fabrication = false;
  design::DesignedRobot d = design::designRobot(robot, dopt);
  for (const auto& w : d.warnings) log::warn("design: " + w);
  SkinnedRobot out = skinnedRobotFromDesign(std::move(d), opt.physics);
  out.build_s = nowSeconds() - t0;
  const auto& m = out.model;
  log::info("skin for simulation: " + std::to_string(m.skin.numVertices()) + " vertices, " +
            std::to_string(m.skin.numTets()) + " tets, " + std::to_string(m.glue.size()) +
            " glue vertices, " + std::to_string(m.contact.candidates.size()) +
            " contact candidates, " + std::to_string(out.sole_groups.size()) + " sole patches (" +
            std::to_string(out.build_s) + " s)");
  return out;
}

}  // namespace skinbot::pipeline
