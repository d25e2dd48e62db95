#pragma once
/// Mass properties of a link from its actual parts: the printed part, the servos in its
/// bays, its bracing unit and its screws, each with its own COM and inertia, combined by
/// the parallel axis theorem.
#include "design/parts/bracing_unit.h"
#include "design/parts/link_part.h"
#include "design/parts/mass_properties.h"
#include "design/robot_spec.h"

namespace skinbot::design {

struct LinkMassOptions {
  double resin_density_kg_m3 = 1150.0;  ///< printed resin (kg/m³), > 0
  /// Solid fraction of printed parts, (0, 1]: sparse infill is modelled as a homogeneous
  /// medium of density resin x infill filling the part's mesh (walls and skins of the print
  /// are not modelled separately; for thin-walled parts use 1).
  double print_infill = 0.4;
  double bracing_infill = 0.4;    ///< the same for bracing units, (0, 1]
  double screw_mass_kg = 0.0008;  ///< per pilot-hole screw (kg), >= 0 (screwMassKg)
};

/// The options matching a robot file's mass section and the part options' screw size.
LinkMassOptions linkMassOptionsFor(const RobotSpec& robot, const LinkPartOptions& part_options);

/// Mass breakdown of one link (world axes at rest; COM in world).
struct LinkMassProperties {
  MassProperties total;
  MassProperties printed;  ///< the printed part (density x infill)
  MassProperties bracing;  ///< zero if none
  MassProperties motors;   ///< the servos seated in this link's bays (boxes of the servo mass)
  MassProperties screws;   ///< point masses at the middle of each pilot hole
  int motor_count = 0, screw_count = 0;
};

/// Combines the link's printed part, the servos in its bays (each a solid box of
/// motor.mass_kg and motor.size_m at MotorBay::servo), its bracing unit (may be null) and one
/// screw per pilot hole. Throws Error(kBadInput) for bad options or a part of another link.
LinkMassProperties computeLinkMass(const SkeletonLink& link, const LinkPart& part,
                                   const BracingUnit* bracing, const MotorSpec& motor,
                                   const LinkMassOptions& options);

}  // namespace skinbot::design
