#include "report/render/render_shaders.h"

#include <cstring>

namespace skinbot::report::render::shaders {

std::string withDefine(const char* source, const char* name) {
  const char* eol = std::strchr(source, '\n');
  const size_t head = eol ? static_cast<size_t>(eol - source) + 1 : 0;
  return std::string(source, head) + "#define " + name + " 1\n" + std::string(source + head);
}

const char* const kSceneVertex = R"GLSL(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
layout(location = 2) in float a_scalar;
layout(location = 3) in vec4 i_m0;
layout(location = 4) in vec4 i_m1;
layout(location = 5) in vec4 i_m2;
layout(location = 6) in vec4 i_m3;
layout(location = 7) in vec4 i_color;
uniform bool u_instanced;
uniform mat4 u_model;
uniform mat3 u_normal_mat;
uniform vec4 u_color;
uniform mat4 u_view_proj;
out vec3 v_pos_W;
out vec3 v_nrm_W;
out float v_scalar;
out vec4 v_color;
void main() {
  vec4 p;
  if (u_instanced) {
    mat4 model = mat4(i_m0, i_m1, i_m2, i_m3);
    p = model * vec4(a_pos, 1.0);
    v_nrm_W = transpose(inverse(mat3(model))) * a_nrm;
    v_color = i_color;
  } else {
    p = u_model * vec4(a_pos, 1.0);
    v_nrm_W = u_normal_mat * a_nrm;
    v_color = u_color;
  }
  v_pos_W = p.xyz;
  v_scalar = a_scalar;
  gl_Position = u_view_proj * p;
}
)GLSL";

// Shared lighting code, pasted into the scene and ground fragment shaders. Gamma 2 (square and
// square root) stands in for the sRGB curve: visually equivalent here and much cheaper than pow()
// on llvmpipe.
#define SKINBOT_LIGHTING_GLSL                                                              \
  "uniform vec3 u_eye_W;\n"                                                                \
  "uniform bool u_ortho;\n"                                                                \
  "uniform vec3 u_view_dir_W;\n"                                                           \
  "uniform vec3 u_key_dir_W;\n"                                                            \
  "uniform vec3 u_fill_dir_W;\n"                                                           \
  "uniform sampler2DShadow u_shadow_map;\n"                                                \
  "uniform mat4 u_light_view_proj;\n"                                                      \
  "uniform float u_shadow_texel;\n"                                                        \
  "uniform float u_normal_offset;\n"                                                       \
  "vec3 toLinear(vec3 c) { return c * c; }\n"                                              \
  "vec3 toSrgb(vec3 c) { return sqrt(clamp(c, 0.0, 1.0)); }\n"                             \
  "vec3 viewVector(vec3 p) { return u_ortho ? -u_view_dir_W : normalize(u_eye_W - p); }\n" \
  "float keyShadow(vec3 p, vec3 n) {\n"                                                    \
  "#ifndef SKINBOT_SHADOWS\n"                                                              \
  "  return 1.0;\n"                                                                        \
  "#else\n"                                                                                \
  "  vec4 q = u_light_view_proj * vec4(p + u_normal_offset * n, 1.0);\n"                   \
  "  vec3 s = q.xyz / q.w * 0.5 + 0.5;\n"                                                  \
  "  if (s.z >= 1.0) return 1.0;\n"                                                        \
  "  float z = s.z - 0.0005, d = 0.9 * u_shadow_texel, sum = 0.0;\n"                       \
  "  sum += texture(u_shadow_map, vec3(s.xy + vec2(-d, -d), z));\n"                        \
  "  sum += texture(u_shadow_map, vec3(s.xy + vec2(d, -d), z));\n"                         \
  "  sum += texture(u_shadow_map, vec3(s.xy + vec2(-d, d), z));\n"                         \
  "  sum += texture(u_shadow_map, vec3(s.xy + vec2(d, d), z));\n"                          \
  "  return 0.25 * sum;\n"                                                                 \
  "#endif\n"                                                                               \
  "}\n"                                                                                    \
  "vec3 shade(vec3 albedo_srgb, vec3 p, vec3 n_in, float spec_strength) {\n"               \
  "  vec3 n = normalize(n_in);\n"                                                          \
  "  vec3 v = viewVector(p);\n"                                                            \
  "  if (!gl_FrontFacing) n = -n;\n"                                                       \
  "  vec3 albedo = toLinear(albedo_srgb);\n"                                               \
  "  float sh = keyShadow(p, n);\n"                                                        \
  "  vec3 sky = vec3(0.36, 0.38, 0.42), ground = vec3(0.20, 0.19, 0.18);\n"                \
  "  vec3 ambient = mix(ground, sky, 0.5 + 0.5 * n.z);\n"                                  \
  "  float key = max(dot(n, u_key_dir_W), 0.0) * sh;\n"                                    \
  "  float fill = max(dot(n, u_fill_dir_W), 0.0);\n"                                       \
  "  vec3 h = normalize(u_key_dir_W + v);\n"                                               \
  "  float spec = spec_strength * pow(max(dot(n, h), 0.0), 40.0) * sh *\n"                 \
  "               step(0.0, dot(n, u_key_dir_W));\n"                                       \
  "  vec3 c = albedo * (ambient + 0.80 * vec3(1.0, 0.98, 0.95) * key +\n"                  \
  "                     0.28 * vec3(0.92, 0.95, 1.0) * fill) + vec3(spec);\n"              \
  "  return toSrgb(c);\n"                                                                  \
  "}\n"

const char* const kSceneFragment =
    "#version 330 core\n"
    "in vec3 v_pos_W;\n"
    "in vec3 v_nrm_W;\n"
    "in float v_scalar;\n"
    "in vec4 v_color;\n"
    "uniform bool u_lit;\n"
    "uniform bool u_use_scalar;\n"
    "uniform sampler2D u_color_map;\n"
    "uniform vec2 u_scalar_range;\n"
    "out vec4 frag_color;\n" SKINBOT_LIGHTING_GLSL
    "void main() {\n"
    "  vec4 base = v_color;\n"
    "  if (u_use_scalar) {\n"
    "    float t = clamp((v_scalar - u_scalar_range.x) / (u_scalar_range.y - u_scalar_range.x),\n"
    "                    0.0, 1.0);\n"
    "    base.rgb = texture(u_color_map, vec2((t * 255.0 + 0.5) / 256.0, 0.5)).rgb;\n"
    "  }\n"
    "  if (!u_lit) { frag_color = base; return; }\n"
    "  frag_color = vec4(shade(base.rgb, v_pos_W, v_nrm_W, 0.22), base.a);\n"
    "}\n";

const char* const kDepthFragment = R"GLSL(#version 330 core
void main() {}
)GLSL";

const char* const kGroundVertex = R"GLSL(#version 330 core
layout(location = 0) in vec3 a_pos;
uniform mat4 u_view_proj;
out vec3 v_pos_W;
void main() {
  v_pos_W = a_pos;
  gl_Position = u_view_proj * vec4(a_pos, 1.0);
}
)GLSL";

const char* const kGroundFragment =
    "#version 330 core\n"
    "in vec3 v_pos_W;\n"
    "uniform vec2 u_center;\n"
    "uniform float u_half_size;\n"
    "uniform float u_spacing;\n"
    "uniform float u_major_every;\n"
    "uniform vec3 u_ground_color;\n"
    "uniform vec3 u_line_color;\n"
    "uniform vec3 u_background;\n"
    "out vec4 frag_color;\n" SKINBOT_LIGHTING_GLSL
    "float gridLine(vec2 coord, float width_px) {\n"
    "  vec2 w = max(fwidth(coord), vec2(1e-6));\n"
    "  vec2 dist_px = abs(fract(coord + 0.5) - 0.5) / w;\n"
    "  float line = 1.0 - clamp(min(dist_px.x, dist_px.y) - 0.5 * width_px + 0.5, 0.0, 1.0);\n"
    "  float density = max(w.x, w.y);\n"  // grid cells per pixel: fade lines out before moire
    "  return line * (1.0 - smoothstep(0.12, 0.45, density));\n"
    "}\n"
    "void main() {\n"
    "  vec2 coord = (v_pos_W.xy - u_center) / u_spacing;\n"
    "  float minor = gridLine(coord, 1.0);\n"
    "  float major = gridLine(coord / u_major_every, 1.6);\n"
    "  vec3 albedo = mix(u_ground_color, u_line_color, 0.45 * minor);\n"
    "  albedo = mix(albedo, u_line_color * 0.9, 0.55 * major);\n"
    "  vec3 c = shade(albedo, v_pos_W, vec3(0.0, 0.0, 1.0), 0.0);\n"
    "  float r = length(v_pos_W.xy - u_center) / u_half_size;\n"
    "  c = mix(c, u_background, smoothstep(0.6, 1.0, r));\n"
    "  frag_color = vec4(c, 1.0);\n"
    "}\n";

const char* const kOverlayVertex = R"GLSL(#version 330 core
layout(location = 0) in vec2 a_ndc;
layout(location = 1) in float a_t;
out float v_t;
void main() {
  v_t = a_t;
  gl_Position = vec4(a_ndc, 0.0, 1.0);
}
)GLSL";

const char* const kOverlayFragment = R"GLSL(#version 330 core
in float v_t;
uniform bool u_use_map;
uniform vec3 u_color;
uniform sampler2D u_color_map;
out vec4 frag_color;
void main() {
  vec3 c = u_use_map ? texture(u_color_map, vec2((clamp(v_t, 0.0, 1.0) * 255.0 + 0.5) / 256.0, 0.5)).rgb
                     : u_color;
  frag_color = vec4(c, 1.0);
}
)GLSL";

}  // namespace skinbot::report::render::shaders
