#pragma once
/// Per-frame data the renderer derives from a Scene and Camera before touching OpenGL: view and
/// clip range, light matrices, instanced primitives and per-frame tube/polygon geometry, and
/// content keys for the mesh cache. No OpenGL here.
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/types.h"
#include "report/render/camera.h"
#include "report/render/render_geometry.h"
#include "report/render/scene.h"

namespace skinbot::report::render {

/// Unit primitives drawn instanced.
enum Prim { kSphere = 0, kCylinder = 1, kCone = 2, kNumPrims = 3 };

/// One instance as the scene vertex shader reads it (attributes 3-7).
struct Instance {
  std::array<float, 16> model;  ///< column-major unit-primitive-to-world transform
  std::array<float, 4> color;   ///< sRGB + opacity
};
static_assert(sizeof(Instance) == 20 * sizeof(float));

/// A range of FrameGeometry::dynamic (a tube or a polygon fan) with its colour.
struct DynamicDraw {
  int first = 0;  ///< first index
  int count = 0;  ///< number of indices
  Vec3 color = Vec3::Zero();
  double opacity = 1.0;
  Vec3 center_W = Vec3::Zero();  ///< for back-to-front sorting
};

/// Geometry of the scene's non-mesh elements for one frame.
struct FrameGeometry {
  std::array<std::vector<Instance>, kNumPrims> opaque;  ///< opaque instances per primitive
  std::vector<std::pair<Prim, Instance>> translucent;   ///< 0 < opacity < 1, scene order
  std::vector<Vec3> translucent_centers;                ///< world centre of each translucent one
  GeometryBuffer dynamic;             ///< tubes (polylines, polygon outlines) and polygon fans
  std::vector<DynamicDraw> tubes;     ///< polylines and polygon outlines
  std::vector<DynamicDraw> polygons;  ///< polygon fills
};

/// Capsules (cylinder + end spheres), joints, points, arrows (shaft + cone), polyline tubes
/// with round ends and polygon fans + outlines. Elements with opacity 0 are skipped.
FrameGeometry buildFrameGeometry(const Scene& scene);

/// Content key of a mesh's uploaded geometry: a 64-bit hash of V, F and vertex_scalar (and
/// their sizes). Equal content gives equal keys in any process.
std::uint64_t meshContentKey(const SceneMesh& mesh);

/// Camera- and light-dependent matrices of one frame.
struct FrameView {
  Mat4 view = Mat4::Identity();       ///< world to camera
  Mat4 view_proj = Mat4::Identity();  ///< world to clip
  double near_m = 0.0, far_m = 0.0;   ///< clip distances used (fitted when the camera has 0)
  Vec3 forward_W = Vec3::UnitX();     ///< unit view direction
  Vec3 key_dir_W = Vec3::UnitZ();     ///< unit direction towards the (world-fixed) key light
  Vec3 fill_dir_W = Vec3::UnitZ();    ///< unit direction towards the camera-relative fill light
  bool shadows = false;               ///< requested and there is something to cast them
  Mat4 light_view_proj = Mat4::Identity();  ///< world to shadow-map clip space
  double shadow_texel_m = 0.0;              ///< world size of one shadow-map texel (m)
};

/// Matrices for rendering `scene` through `camera` into a width x height image. With
/// camera.near_m or far_m at 0 the clip range is fitted to the scene bounds (ground included).
/// The light frustum covers the shadow casters (sceneBounds without ground) and, in depth, the
/// ground. Throws Error(kBadInput) for an invalid clip range or eye == target.
FrameView frameView(const Scene& scene, const Camera& camera, int width, int height, bool shadows,
                    int shadow_map_size);

/// Distance of p_W in front of the camera of view matrix V (m).
inline double viewDepth(const Mat4& V, const Vec3& p_W) {
  return -(V.block<1, 3>(2, 0).dot(p_W.transpose()) + V(2, 3));
}

}  // namespace skinbot::report::render
