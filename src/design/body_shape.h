#pragma once
/// The body shape of a built-in robot: implicit primitives (ellipsoids, round cones)
/// described in robots/<name>/shape.toml, placed relative to the robot's rest skeleton.
#include <filesystem>

#include "design/robot_spec.h"
#include "mesh/implicit_shape.h"
#include "mesh/mesh_implicit.h"

namespace skinbot::design {

struct BodyShape {
  mesh::ImplicitShape shape;          ///< in world coordinates at rest (m)
  mesh::ImplicitMeshOptions meshing;  ///< grid cell size and smoothing for meshing
};

/// Loads a shape file. Primitive coordinates are in the body frame (origin at the torso
/// centre, axes as the world's); `[[shape.limb]]` places a round cone along one template
/// leg link of all four legs, `[[shape.link]]` along one named link; `mirror_y = true`
/// adds the y-mirrored copy of an ellipsoid or capsule. Errors name the file, line and key.
BodyShape loadBodyShape(const std::filesystem::path& shape_toml, const RobotSpec& robot);

}  // namespace skinbot::design
