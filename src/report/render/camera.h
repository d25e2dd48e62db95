#pragma once
/// Cameras for the off-screen renderer: a look-at camera (perspective or orthographic),
/// auto-fitting presets and the projection used by the renderer, exposed so that tests
/// and report code can find where a world point lands in an image.
///
/// Conventions: the world is z-up; a robot's forward is +x and its left is +y. Pixel
/// coordinates have x to the right and y down, with pixel (i, j) covering [i, i+1) x [j, j+1)
/// (so its centre is at (i + 0.5, j + 0.5)), matching report::Image's top-row-first layout.
#include <limits>
#include <optional>

#include "core/types.h"

namespace skinbot::report::render {

/// An axis-aligned box in world coordinates (m). A default-constructed box is empty.
struct Box3 {
  Vec3 min = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 max = Vec3::Constant(-std::numeric_limits<double>::infinity());

  /// True while nothing has been added (min > max on some axis).
  [[nodiscard]] bool empty() const { return (min.array() > max.array()).any(); }
  /// Grows the box to contain p_W.
  void extend(const Vec3& p_W) {
    min = min.cwiseMin(p_W);
    max = max.cwiseMax(p_W);
  }
  /// Grows the box to contain another box (no-op for an empty one).
  void extend(const Box3& other) {
    if (other.empty()) return;
    extend(other.min);
    extend(other.max);
  }
  [[nodiscard]] Vec3 center() const { return 0.5 * (min + max); }
  [[nodiscard]] Vec3 size() const { return max - min; }
  /// Corner k in 0..7: bit 0 picks max.x, bit 1 max.y, bit 2 max.z.
  [[nodiscard]] Vec3 corner(int k) const {
    return {(k & 1) ? max.x() : min.x(), (k & 2) ? max.y() : min.y(), (k & 4) ? max.z() : min.z()};
  }
};

/// A look-at camera. All positions in world coordinates (m).
struct Camera {
  Vec3 eye_W = Vec3(2.0, -2.0, 1.5);  ///< camera position
  Vec3 target_W = Vec3::Zero();       ///< point looked at (centre of the image)
  Vec3 up_W = Vec3::UnitZ();          ///< approximate up direction; need not be orthogonal
  double fov_y_deg = 35.0;            ///< vertical field of view (perspective), in (0, 180)
  bool orthographic = false;          ///< orthographic projection instead of perspective
  double ortho_half_height_m = 1.0;   ///< half the visible height (orthographic), > 0
  /// Clip distances along the view direction (m). 0 means "fit to the scene" (the
  /// renderer chooses them from the scene bounds); when set, 0 < near_m < far_m.
  double near_m = 0.0;
  double far_m = 0.0;
};

/// Camera presets. All look at the fitted box from a fixed direction and choose the
/// distance (perspective) or half-height (orthographic) so the box fills the view with a
/// margin.
enum class CameraPreset {
  kPerspective,  ///< 3/4 view from front-right and above (the robot's forward is +x)
  kFollow,       ///< like kPerspective, but centred on a follow target (see cameraPreset)
  kTop,          ///< orthographic, looking down -z; +x to the right, +y up in the image
  kSide,         ///< orthographic, from the robot's right (-y) looking +y; +x to the right
  kFront,        ///< orthographic, from the front (+x) looking -x; +y (robot's left) to the right
};

/// Returns a camera of the given preset that sees the whole box.
///   preset          which view
///   bounds_W        box to keep in view (non-empty); for kFollow the box is moved so its centre
///                   is follow_target_W (pass a constant box, e.g. the robot's nominal bounds, to
///                   keep the camera distance steady while following)
///   aspect          image width / height, > 0
///   follow_target_W kFollow only: point to centre on (default: the box centre)
///   margin          fraction of the half-extent kept free around the box, in [0, 0.9)
/// Throws Error(kBadInput) for an empty box, aspect <= 0 or a margin out of range.
Camera cameraPreset(CameraPreset preset, const Box3& bounds_W, double aspect,
                    const std::optional<Vec3>& follow_target_W = std::nullopt,
                    double margin = 0.08);

/// World-to-camera transform (OpenGL convention: camera at the origin looking down -z,
/// y up). Throws Error(kBadInput) when eye == target.
Mat4 viewMatrix(const Camera& camera);

/// Camera-to-clip projection (OpenGL convention, clip z in [-w, w]).
///   aspect         width / height
///   near_m, far_m  clip distances, 0 < near_m < far_m
Mat4 projectionMatrix(const Camera& camera, double aspect, double near_m, double far_m);

/// A world point seen through a camera.
struct ProjectedPoint {
  Vec2 pixel;      ///< (x right, y down) in pixels; the image spans [0, width] x [0, height]
  double depth_m;  ///< distance in front of the camera along the view direction (m)
  bool in_front;   ///< depth_m > 0 (for perspective cameras pixel is meaningless otherwise)
};

/// Projects p_W into an image of width x height pixels (x and y independent of near/far).
ProjectedPoint projectToPixel(const Camera& camera, int width, int height, const Vec3& p_W);

}  // namespace skinbot::report::render
