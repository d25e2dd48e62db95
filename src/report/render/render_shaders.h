#pragma once
#include <string>

/// GLSL 3.30 core sources of the renderer's programs (kept apart from the GL driver code).
/// The scene and ground fragment shaders sample the shadow map only when compiled with
/// SKINBOT_SHADOWS defined (see withDefine): llvmpipe runs both sides of a uniform branch, so a
/// runtime switch would pay for the shadow lookups even with shadows off.
namespace skinbot::report::render::shaders {

/// Lit geometry (meshes, tubes, polygons, instanced primitives). Attributes: 0 position,
/// 1 normal, 2 scalar; 3-6 per-instance model matrix columns, 7 per-instance RGBA colour.
extern const char* const kSceneVertex;
/// Blinn-Phong with key light (shadowed), fill light and hemisphere ambient; optional colour
/// map lookup of the interpolated scalar; gamma-aware (sRGB in, sRGB out).
extern const char* const kSceneFragment;
/// Depth-only pass into the shadow map (same vertex shader as the scene).
extern const char* const kDepthFragment;
/// Ground square at z = 0 with anti-aliased minor/major grid lines, shadow, rim fade.
extern const char* const kGroundVertex;
extern const char* const kGroundFragment;
/// Screen-space quads (colour bar and its frame): attribute 0 NDC xy, 1 map coordinate.
extern const char* const kOverlayVertex;
extern const char* const kOverlayFragment;

/// `source` with "#define <name> 1" inserted after its #version line.
std::string withDefine(const char* source, const char* name);

}  // namespace skinbot::report::render::shaders
