#pragma once
/// Scenes of the design stage for the renderer: the skeletal line inside the body, the
/// glue vertices by link, the sole patches seen from below, and the printed parts.
#include <memory>
#include <vector>

#include "design/design_robot.h"
#include "report/render/camera.h"
#include "report/render/scene.h"

namespace skinbot::scenes {

/// Distinct colour k (RGB in [0, 1]) of a qualitative palette; k wraps around.
Vec3 categoryColour(int k);

/// The skeletal line (one colour per branch: torso, four limbs, head, tail) inside the
/// translucent body, with a sphere at every joint of the skeleton.
report::render::Scene skeletalLineScene(const design::RobotSpec& robot,
                                        std::shared_ptr<const TriMesh> body,
                                        const design::SkeletalLine& line);

/// The printed parts (links with motor bays, servos, bracing units) inside the translucent
/// skin outer surface.
report::render::Scene partsScene(const design::DesignedRobot& d,
                                 std::shared_ptr<const TriMesh> skin);

/// The skin's outer surface (translucent) with a sphere at every glue vertex in its link's
/// colour, and the skeleton's link segments.
report::render::Scene glueScene(const design::DesignedRobot& d,
                                std::shared_ptr<const TriMesh> skin);

/// The sole patches (spheres at their vertices, one colour per patch) under the skin.
report::render::Scene solesScene(const design::DesignedRobot& d,
                                 std::shared_ptr<const TriMesh> skin);

/// Orthographic camera looking up from below the ground at the box (x to the right).
report::render::Camera bottomCamera(const report::render::Box3& bounds_W, double aspect);

}  // namespace skinbot::scenes
