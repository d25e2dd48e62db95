#pragma once
/// The soles the space-time problem needs, from a robot description: the sole centre on each
/// foot link, its circumradius and outline.
#include <vector>

#include "design/design_robot.h"
#include "design/robot_spec.h"
#include "motion/gait_plan.h"
#include "motion/spacetime/spacetime_problem.h"

namespace skinbot::motion {

/// One SpacetimeFoot per plan foot (plan.feet order) from the skeleton alone: the sole centre
/// under the foot tip (endW() of the foot link, at z = 0 in the rest pose), radius half the foot
/// link's width plus the foot skin thickness, a circular outline. Throws Error(kBadInput) when a
/// plan foot names no link of `robot`.
std::vector<SpacetimeFoot> feetFromRobot(const design::RobotSpec& robot, const GaitPlan& plan);

/// The same from a designed robot's sole patches (DesignedRobot::soles, outer-surface vertices):
/// the sole centre is the centroid of the foot's sole vertices, the radius their largest
/// horizontal distance from it, the outline their horizontal offsets. Falls back to
/// feetFromRobot for a foot without patches.
std::vector<SpacetimeFoot> feetFromDesign(const design::DesignedRobot& design,
                                          const GaitPlan& plan);

/// SpacetimeOptions with the robot's servo speed limit (RobotSpec::motor.max_speed_rad_s); the
/// rest at their defaults.
SpacetimeOptions spacetimeOptionsFor(const design::RobotSpec& robot);

/// Adds the skin to the skeleton as static extra link mass (DESIGN.md initialization): each
/// vertex of `skin` carries a quarter of the mass (volume x density) of every tet touching it,
/// and that lumped mass joins the link skinning(v) follows (mass, COM, inertia about the COM,
/// in the link frame at the rest configuration q_rest).
///   model          floating-base model (modified in place)
///   q_rest         nq rest configuration the skin's rest positions belong to
///   skin           tet mesh, V in metres in the world frame at rest
///   skinning       #V link index per vertex (rows of model.links)
///   density_kg_m3  rubber density (> 0)
/// Returns the skin mass added (kg). Throws Error(kBadInput) on size or index mismatches.
double addSkinMass(physics::multibody::Model& model, const VecX& q_rest, const TetMesh& skin,
                   const VecXi& skinning, double density_kg_m3);

}  // namespace skinbot::motion
