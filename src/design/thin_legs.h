#pragma once
/// The refusal of a body whose legs are too thin for the robot's servo (issue 14 item 3).
#include "design/robot_spec.h"
#include "design/template_embedding.h"
#include "mesh/tri_mesh.h"

namespace skinbot::design {

/// Throws Error(kBadInput) naming every leg joint of `emb.servo_misfits` (leg, joint, the
/// body depth there and the depth the servo needs, mm), the servo and the body length (m, the
/// x extent of `body`, world frame), and what would make it fit. Precondition: servo_misfits
/// is not empty.
[[noreturn]] void refuseThinLegs(const RobotSpec& robot, const EmbeddedSkeleton& emb,
                                 const TriMesh& body);

}  // namespace skinbot::design
