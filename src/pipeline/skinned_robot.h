#pragma once
/// A robot turned into a simulation model through the design stage (the one route:
/// design::designRobot, then design::toCoupledModel): the designed skin shell at the
/// simulation's resolution, its glue vertices and sole patches, the parts' masses, and the
/// skeleton as a floating multibody model (DESIGN.md "Coupling", "Contact").
#include <vector>

#include "design/design_robot.h"
#include "design/robot_spec.h"
#include "design/to_coupled_model.h"
#include "physics/coupling/coupled_model.h"
#include "physics/coupling/coupled_step.h"
#include "pipeline/scenario.h"

namespace skinbot::pipeline {

struct SkinnedRobotOptions {
  /// Total skin vertices of the simulated shell (one prism layer: twice the outer surface),
  /// [200, 500000]; 0 = the robot's own resolution (robot.skin.tet_mesh_vertices).
  int skin_vertices = 3000;
  design::CoupledModelOptions physics;  ///< damping, friction, E override, gravity, servo gains
};

struct SkinnedRobot {
  design::DesignedRobot design;  ///< the design at the simulation's resolution (no molds)
  physics::coupling::CoupledModel model;
  VecX q0;  ///< rest configuration (7 + joints)
  /// The sole patches as the condensation's contact groups (5 per foot; empty when the skin is
  /// too coarse for patches, see design.warnings).
  std::vector<physics::coupling::ContactGroup> sole_groups;
  double build_s = 0;  ///< time to design the skin and build the model (s)
};

/// The options of a scenario's [simulation] table: skin resolution, modulus override, gravity,
/// contact, friction, servo gains, skin damping, and [motion] timestep_s.
SkinnedRobotOptions skinnedRobotOptions(const Scenario& scenario);

/// Designs `robot` at options.skin_vertices (skeletal line and fabrication off: they do not
/// change the simulated model) and builds its coupled model. Throws Error naming what failed
/// (e.g. a link that gets no glue vertices).
SkinnedRobot buildSkinnedRobot(const design::RobotSpec& robot, const SkinnedRobotOptions& options);

/// The coupled model of a design that exists already (e.g. `skinbot run` when the simulation's
/// resolution equals the design's).
SkinnedRobot skinnedRobotFromDesign(design::DesignedRobot design,
                                    const design::CoupledModelOptions& physics);

}  // namespace skinbot::pipeline
