#pragma once
/// The one route from a designed robot to the physics: the design stage's skin shell (with its
/// folding and soft regions), glue vertices, sole patches and the parts' mass properties become
/// the coupled simulation model (DESIGN.md "Coupling", "Contact", "Condensation").
/// `skinbot simulate`, `skinbot run` and the motion stage all build their model here.
#include <optional>
#include <vector>

#include "core/types.h"
#include "design/design_robot.h"
#include "physics/coupling/coupled_model.h"
#include "physics/coupling/coupled_step.h"

namespace skinbot::design {

/// Physical settings of the simulation that the design does not fix.
struct CoupledModelOptions {
  /// Mass-proportional skin damping alpha (1/s, >= 0; it also damps rigid translation, so 0
  /// for momentum checks). Default 2.
  double rayleigh_alpha_per_s = 2.0;
  double friction_mu = 0.8;  ///< Coulomb coefficient of the skin on the ground (>= 0)
  /// Overrides the robot's skin Young's modulus (Pa, > 0); soft regions keep their factor.
  std::optional<double> youngs_modulus_pa;
  bool gravity = true;        ///< (0, 0, -9.81) m/s² on skeleton and skin
  bool contact = true;        ///< ground contact of the foot-zone vertices
  double timestep_s = 0.005;  ///< (s, > 0)
  double kp_nm_per_rad = 20.0;  ///< servo stiffness (N·m/rad, > 0)
  double kd_nms_per_rad = 0.3;  ///< servo damping (N·m·s/rad, >= 0)
};

/// The coupled model of `design` (designRobot's result):
///   skeleton  toMultibodyModel(design.robot): link masses, COMs and inertias from the parts,
///             the payload in the torso, the motor's torque limit;
///   skin      design.shell.tets with one material per region (base skin, then
///             robot.skin.soft_regions scaled), lumped mass from the robot's skin density;
///   glue      design.glue, attached at the rest configuration restConfiguration(design.robot);
///   contact   outer skin vertices below robot.foot_zone_height_m (soles and lower foot sides).
/// The skeleton's total mass plus the skin's equals design.weight_kg. Throws Error(kBadInput)
/// when an option is out of range or the model does not validate.
physics::coupling::CoupledModel toCoupledModel(const DesignedRobot& design,
                                               const CoupledModelOptions& options = {});

/// The sole patches of `design` (5 per foot, feet in link order) as the condensation's contact
/// groups: one force variable per patch, spread over its vertices by their lumped skin masses
/// (`skin_mass_kg`: FemModel::vertex_mass_kg of the model built from the same design, #V).
std::vector<physics::coupling::ContactGroup> soleContactGroups(const DesignedRobot& design,
                                                               const VecX& skin_mass_kg);

}  // namespace skinbot::design
