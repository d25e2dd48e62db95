#pragma once
/// A built-in (or user) robot turned into a simulation model: the skin shell meshed at a
/// chosen resolution, glue vertices from the bracing units, sole contact candidates, and the
/// skeleton as a floating multibody model (DESIGN.md "Coupling", "Contact").
#include <optional>
#include <vector>

#include "design/glue_vertices.h"
#include "design/robot_spec.h"
#include "design/skin_shell.h"
#include "design/sole_patches.h"
#include "physics/coupling/coupled_model.h"

namespace skinbot::pipeline {

struct SkinnedRobotOptions {
  int skin_vertices = 3000;  ///< total skin vertices (one layer: twice the surface), >= 200
  double rayleigh_alpha_per_s = 2.0;  ///< skin mass damping (1/s)
  double friction_mu = 0.8;
  std::optional<double> youngs_modulus_pa;  ///< overrides the robot's skin E
  bool gravity = true;
  bool contact = true;
  double timestep_s = 0.005;
  double kp_nm_per_rad = 20.0, kd_nms_per_rad = 0.3;
};

struct SkinnedRobot {
  design::SkinShell shell;
  design::GlueVertices glue;
  std::vector<design::SolePatch> soles;
  physics::coupling::CoupledModel model;
  VecX q0;                          ///< rest configuration
  std::vector<int> outer_vertices;  ///< skin vertices on the outer surface (rows 0.. of tets.V)
  MatX3i outer_faces;               ///< outer surface triangles (skin vertex indices)
  double build_s = 0;               ///< time to mesh the skin and find glue (s)
};

/// Builds the simulation model of `robot`. Throws Error naming what failed (e.g. a link that
/// gets no glue vertices).
SkinnedRobot buildSkinnedRobot(const design::RobotSpec& robot, const SkinnedRobotOptions& options);

}  // namespace skinbot::pipeline
