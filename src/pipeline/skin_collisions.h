#pragma once
/// Skin collision set-up for a skinned robot: skin-bracing capsules along the printed links
/// and skin self-collision (penalty terms of the coupled step, physics/coupling/skin_collision.h).
#include <string>

#include "design/robot_spec.h"
#include "pipeline/skinned_robot.h"

namespace skinbot::pipeline {

enum class SkinCollisions {
  kNone,     ///< no collision terms
  kBracing,  ///< inner skin vertices (not glued) against one capsule per printed link
  kAll,      ///< bracing capsules and outer-surface self-collision
  kSelf,     ///< self-collision only
};

/// Parses "none" | "bracing" | "all" | "self"; throws Error(kBadInput) naming `what`.
SkinCollisions parseSkinCollisions(const std::string& name, const std::string& what);

/// Fills sr.model.collision. Capsules run along each link's printed segment (startW..endW)
/// in the link frame with half the printed width as radius, shrunk to 80 % of the distance
/// to the nearest free inner skin vertex at rest (minus the contact margin, at least 1 mm)
/// so that no vertex starts in contact; glue vertices are never tested.
void addSkinCollisions(SkinnedRobot& sr, const design::RobotSpec& robot, SkinCollisions mode);

}  // namespace skinbot::pipeline
