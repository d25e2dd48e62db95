#pragma once
/// Skeleton templates (robots/templates/<name>.toml): torso with optional spine joints,
/// four legs of the same chain of links, optional tail and neck chains.
#include <filesystem>
#include <string>
#include <vector>

#include "core/types.h"

namespace skinbot::design {

/// One link of a template leg, in the leg frame (origin at the hip, x forward, y outward
/// for the left legs, z up; right legs mirror it).
struct TemplateLegLink {
  std::string name, joint;
  Vec3 axis = Vec3::UnitZ();       ///< joint axis (unit)
  Vec3 direction = Vec3::UnitY();  ///< rest direction hip -> foot (unit)
  double relative_length = 1.0;    ///< share of the leg's length used by the embedding, > 0
};

struct SkeletonTemplate {
  std::string name, title;
  int spine_joints = 0, tail_joints = 0, neck_joints = 0;
  Vec3 spine_axis = Vec3::UnitZ(), tail_axis = Vec3::UnitZ(), neck_axis = Vec3::UnitZ();
  std::vector<TemplateLegLink> leg;
};

/// Reads and validates a template file. Errors name the file, line and key.
SkeletonTemplate loadSkeletonTemplate(const std::filesystem::path& file);

}  // namespace skinbot::design
