#include "design/parts/link_mass.h"

#include "core/error.h"

namespace skinbot::design {

LinkMassOptions linkMassOptionsFor(const RobotSpec& robot, const LinkPartOptions& po) {
  LinkMassOptions o;
  o.resin_density_kg_m3 = robot.resin_density_kg_m3;
  o.print_infill = robot.print_infill;
  o.bracing_infill = robot.print_infill;
  o.screw_mass_kg = screwMassKg(po.screw);
  return o;
}

LinkMassProperties computeLinkMass(const SkeletonLink& link, const LinkPart& part,
                                   const BracingUnit* bracing, const MotorSpec& motor,
                                   const LinkMassOptions& o) {
  if (!(o.resin_density_kg_m3 > 0))
    throwBadInput("LinkMassOptions.resin_density_kg_m3 must be > 0");
  if (!(o.print_infill > 0 && o.print_infill <= 1))
    throwBadInput("LinkMassOptions.print_infill must be in (0, 1]");
  if (!(o.bracing_infill > 0 && o.bracing_infill <= 1))
    throwBadInput("LinkMassOptions.bracing_infill must be in (0, 1]");
  if (!(o.screw_mass_kg >= 0)) throwBadInput("LinkMassOptions.screw_mass_kg must be >= 0");
  if (part.link_name != link.name)
    throwBadInput("computeLinkMass: part of '" + part.link_name + "' given for link '" + link.name +
                  "'");
  LinkMassProperties r;
  r.printed = meshMassProperties(part.mesh_W, o.resin_density_kg_m3 * o.print_infill);
  if (bracing && bracing->mesh_W.numFaces() > 0) {
    if (bracing->link_name != link.name)
      throwBadInput("computeLinkMass: bracing unit of '" + bracing->link_name +
                    "' given for link '" + link.name + "'");
    r.bracing = meshMassProperties(bracing->mesh_W, o.resin_density_kg_m3 * o.bracing_infill);
  }
  for (const MotorBay& b : part.bays) {
    r.motors = combineMassProperties(
        r.motors,
        boxMassProperties(motor.mass_kg, motor.size_m, b.servo.frame.R_WF, b.servo.frame.p_WF));
    ++r.motor_count;
  }
  r.motors.volume_m3 = 0;  // not printed
  for (const PilotHole& h : part.holes) {
    r.screws = combineMassProperties(
        r.screws, pointMassProperties(o.screw_mass_kg, h.p_W + 0.5 * h.depth_m * h.drill_W));
    ++r.screw_count;
  }
  r.total = combineMassProperties(combineMassProperties(r.printed, r.bracing),
                                  combineMassProperties(r.motors, r.screws));
  return r;
}

}  // namespace skinbot::design
