#include "report/render/renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <malloc.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <unordered_map>
#include <vector>

#include "core/error.h"
#include "report/render/color_bar_labels.h"
#include "report/render/render_frame.h"
#include "report/render/render_geometry.h"
#include "report/render/render_gl.h"
#include "report/render/render_shaders.h"

namespace skinbot::report::render {
namespace {

constexpr int kCacheKeepFrames = 8;  // drop cached meshes unused for this many frames

struct CachedMesh {
  gl::Geometry geometry;
  Vec3 center_M = Vec3::Zero();  // bounding-box centre in the mesh frame (for sorting)
  std::int64_t last_used = 0;
};

/// A translucent thing drawn on its own, back to front.
struct TranslucentItem {
  enum Kind { kMesh, kTube, kInstance } kind;
  int index;     // into scene.meshes, FrameGeometry::tubes, or FrameGeometry::translucent
  double depth;  // view depth of its centre
};

bool mirrors(const Mat4& T) { return T.topLeftCorner<3, 3>().determinant() < 0.0; }

}  // namespace

struct Renderer::Impl {
  RenderOptions opt;
  std::unique_ptr<RenderBackend> backend;
  RenderStats stats;
  std::int64_t frame = 0;

  // Scene and ground programs without ([0]) and with ([1]) shadow-map lookups.
  std::array<gl::Program, 2> scene_progs, ground_progs;
  gl::Program depth_prog, overlay_prog;
  std::array<gl::Geometry, kNumPrims> prims;
  gl::Geometry dynamic, ground;
  GLuint instance_vbo = 0, overlay_vao = 0, overlay_vbo = 0;
  std::array<GLuint, 3> color_maps{};
  GLuint msaa_fbo = 0, msaa_color = 0, msaa_depth = 0;
  int target_w = 0, target_h = 0, samples = 0;
  GLuint shadow_fbo = 0, shadow_tex = 0;
  std::unordered_map<std::uint64_t, CachedMesh> cache;

  Impl(const RenderOptions& o, std::unique_ptr<RenderBackend> b) : opt(o), backend(std::move(b)) {
    backend->makeCurrent(opt.width, opt.height);
    const std::string scene_shadowed =
        shaders::withDefine(shaders::kSceneFragment, "SKINBOT_SHADOWS");
    const std::string ground_shadowed =
        shaders::withDefine(shaders::kGroundFragment, "SKINBOT_SHADOWS");
    scene_progs[0] = gl::Program(shaders::kSceneVertex, shaders::kSceneFragment, "scene");
    scene_progs[1] = gl::Program(shaders::kSceneVertex, scene_shadowed.c_str(), "scene+shadows");
    ground_progs[0] = gl::Program(shaders::kGroundVertex, shaders::kGroundFragment, "ground");
    ground_progs[1] =
        gl::Program(shaders::kGroundVertex, ground_shadowed.c_str(), "ground+shadows");
    depth_prog = gl::Program(shaders::kSceneVertex, shaders::kDepthFragment, "shadow depth");
    overlay_prog = gl::Program(shaders::kOverlayVertex, shaders::kOverlayFragment, "overlay");
    prims[kSphere] = gl::createGeometry(unitSphere(32, 16), true, false);
    prims[kCylinder] = gl::createGeometry(unitCylinder(32), true, false);
    prims[kCone] = gl::createGeometry(unitCone(32), true, false);
    dynamic = gl::createGeometry(GeometryBuffer{}, false, true);
    ground = gl::createGeometry(GeometryBuffer{}, false, true);
    glGenBuffers(1, &instance_vbo);
    createOverlay();
    createColorMaps();
    createShadowMap();
    gl::checkError("renderer setup");
  }

  ~Impl() {
    try {
      backend->makeCurrent(std::max(target_w, 1), std::max(target_h, 1));
    } catch (...) {
      return;  // no context: the GL objects go with it
    }
    for (auto& [key, m] : cache) gl::destroyGeometry(&m.geometry);
    for (auto& p : prims) gl::destroyGeometry(&p);
    gl::destroyGeometry(&dynamic);
    gl::destroyGeometry(&ground);
    glDeleteBuffers(1, &instance_vbo);
    glDeleteBuffers(1, &overlay_vbo);
    glDeleteVertexArrays(1, &overlay_vao);
    glDeleteTextures(3, color_maps.data());
    destroyTargets();
    glDeleteFramebuffers(1, &shadow_fbo);
    glDeleteTextures(1, &shadow_tex);
  }

  void createOverlay() {
    glGenVertexArrays(1, &overlay_vao);
    glGenBuffers(1, &overlay_vbo);
    glBindVertexArray(overlay_vao);
    glBindBuffer(GL_ARRAY_BUFFER, overlay_vbo);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, 3 * sizeof(float),
                          reinterpret_cast<void*>(2 * sizeof(float)));
    glBindVertexArray(0);
  }

  void createColorMaps() {
    glGenTextures(3, color_maps.data());
    for (int m = 0; m < 3; ++m) {
      std::vector<std::uint8_t> texels(256 * 3);
      for (int i = 0; i < 256; ++i) {
        const Vec3 c = colorMapRgb(static_cast<ColorMap>(m), i / 255.0);
        for (int k = 0; k < 3; ++k)
          texels[3 * i + k] = static_cast<std::uint8_t>(std::lround(255.0 * c[k]));
      }
      glBindTexture(GL_TEXTURE_2D, color_maps[m]);
      glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, 256, 1, 0, GL_RGB, GL_UNSIGNED_BYTE, texels.data());
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    }
  }

  void createShadowMap() {
    const int n = opt.shadow_map_size;
    glGenTextures(1, &shadow_tex);
    glBindTexture(GL_TEXTURE_2D, shadow_tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, n, n, 0, GL_DEPTH_COMPONENT, GL_FLOAT,
                 nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_BORDER);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_BORDER);
    const float border[4] = {1.f, 1.f, 1.f, 1.f};
    glTexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, border);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    glGenFramebuffers(1, &shadow_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow_tex, 0);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throwInternal("renderer: the shadow-map framebuffer is incomplete");
    glBindFramebuffer(GL_FRAMEBUFFER, backend->defaultFramebuffer());
  }

  void destroyTargets() {
    if (msaa_fbo) glDeleteFramebuffers(1, &msaa_fbo);
    if (msaa_color) glDeleteRenderbuffers(1, &msaa_color);
    if (msaa_depth) glDeleteRenderbuffers(1, &msaa_depth);
    msaa_fbo = msaa_color = msaa_depth = 0;
  }

  /// (Re)creates the multisampled colour+depth target at the current size.
  void ensureTargets() {
    if (target_w == opt.width && target_h == opt.height) return;
    destroyTargets();
    target_w = opt.width;
    target_h = opt.height;
    GLint max_samples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    samples = opt.msaa_samples <= 1 ? 0 : std::min(opt.msaa_samples, static_cast<int>(max_samples));
    if (samples <= 1) return;  // draw straight into the default framebuffer
    glGenRenderbuffers(1, &msaa_color);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_color);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, target_w, target_h);
    glGenRenderbuffers(1, &msaa_depth);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, target_w,
                                     target_h);
    glGenFramebuffers(1, &msaa_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_color);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa_depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throwInternal("renderer: the " + std::to_string(samples) +
                    "x multisampled framebuffer is incomplete");
  }

  /// Returns the cached geometry of scene mesh m, uploading it if its content is new.
  CachedMesh& cachedMesh(const SceneMesh& m) {
    const std::uint64_t key = meshContentKey(m);
    auto it = cache.find(key);
    if (it == cache.end()) {
      GeometryBuffer buf;
      appendSmoothMesh(*m.mesh, m.vertex_scalar, &buf);
      CachedMesh c;
      c.geometry = gl::createGeometry(buf, false, false);
      if (m.mesh->numVertices() > 0)
        c.center_M =
            0.5 * (m.mesh->V.colwise().minCoeff() + m.mesh->V.colwise().maxCoeff()).transpose();
      it = cache.emplace(key, std::move(c)).first;
      ++stats.meshes_uploaded;
    } else if (it->second.last_used != frame) {
      ++stats.meshes_reused;
    }
    it->second.last_used = frame;
    return it->second;
  }

  void evictCache() {
    for (auto it = cache.begin(); it != cache.end();) {
      if (frame - it->second.last_used >= kCacheKeepFrames) {
        gl::destroyGeometry(&it->second.geometry);
        it = cache.erase(it);
      } else {
        ++it;
      }
    }
  }

  Image render(const Scene& scene, const Camera& camera);

  // ---- per-frame state, valid during render() ----
  const Scene* scene_ = nullptr;
  const FrameGeometry* fg_ = nullptr;
  std::vector<CachedMesh*> meshes_;  // geometry of scene.meshes[i]
  std::array<int, kNumPrims> prim_first_{};
  int translucent_first_ = 0;

  void uploadFrame(const FrameGeometry& fg);
  void setMeshUniforms(const SceneMesh& m, const gl::Program& prog, bool colour) const;
  void setIdentityModel(const gl::Program& prog) const;
  void drawOpaque(const gl::Program& prog, bool shadow_pass);
  void drawGround(const gl::Program& prog);
  void drawTranslucent(const gl::Program& prog, const FrameView& fv);
  void drawColorBar(const Scene& scene);
  void setLighting(const gl::Program& prog, const Camera& camera, const FrameView& fv) const;
};

Image Renderer::Impl::render(const Scene& scene, const Camera& camera) {
  const auto t0 = std::chrono::steady_clock::now();
  validateScene(scene);
  stats = RenderStats{};
  ++frame;
  const int w = opt.width, h = opt.height;
  const FrameView fv = frameView(scene, camera, w, h, opt.shadows, opt.shadow_map_size);
  backend->makeCurrent(w, h);
  ensureTargets();

  const FrameGeometry fg = buildFrameGeometry(scene);
  scene_ = &scene;
  fg_ = &fg;
  uploadFrame(fg);

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_BLEND);

  if (fv.shadows) {
    glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
    glViewport(0, 0, opt.shadow_map_size, opt.shadow_map_size);
    glClear(GL_DEPTH_BUFFER_BIT);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(2.0f, 4.0f);
    depth_prog.use();
    depth_prog.set("u_view_proj", fv.light_view_proj);
    drawOpaque(depth_prog, true);
    glDisable(GL_POLYGON_OFFSET_FILL);
  }

  glBindFramebuffer(GL_FRAMEBUFFER, samples > 1 ? msaa_fbo : backend->defaultFramebuffer());
  glViewport(0, 0, w, h);
  glClearColor(static_cast<float>(opt.background.x()), static_cast<float>(opt.background.y()),
               static_cast<float>(opt.background.z()), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, shadow_tex);
  glActiveTexture(GL_TEXTURE0);

  const gl::Program& ground_prog = ground_progs[fv.shadows ? 1 : 0];
  const gl::Program& scene_prog = scene_progs[fv.shadows ? 1 : 0];
  if (scene.ground.enabled) {
    setLighting(ground_prog, camera, fv);
    drawGround(ground_prog);
  }
  setLighting(scene_prog, camera, fv);
  drawOpaque(scene_prog, false);
  drawTranslucent(scene_prog, fv);
  drawColorBar(scene);

  // Resolve the multisampled image into the backend's single-sample framebuffer, read it.
  if (samples > 1) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, backend->defaultFramebuffer());
    glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, backend->defaultFramebuffer());
  gl::checkError("render");
  Image image = backend->readPixels();
  if (const auto legend = colorBarLegend(scene, w, h)) drawColorBarLabels(&image, *legend);
  scene_ = nullptr;
  fg_ = nullptr;
  evictCache();
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return image;
}

void Renderer::Impl::uploadFrame(const FrameGeometry& fg) {
  meshes_.clear();
  for (const SceneMesh& m : scene_->meshes) meshes_.push_back(&cachedMesh(m));
  gl::updateGeometry(fg.dynamic, &dynamic);
  std::vector<Instance> instances;
  for (int p = 0; p < kNumPrims; ++p) {
    prim_first_[p] = static_cast<int>(instances.size());
    instances.insert(instances.end(), fg.opaque[p].begin(), fg.opaque[p].end());
  }
  translucent_first_ = static_cast<int>(instances.size());
  for (const auto& [p, in] : fg.translucent) instances.push_back(in);
  glBindBuffer(GL_ARRAY_BUFFER, instance_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(instances.size() * sizeof(Instance)),
               instances.empty() ? nullptr : instances.data(), GL_STREAM_DRAW);
}

void Renderer::Impl::setLighting(const gl::Program& prog, const Camera& camera,
                                 const FrameView& fv) const {
  prog.use();
  prog.set("u_view_proj", fv.view_proj);
  prog.set("u_eye_W", camera.eye_W);
  prog.set("u_ortho", camera.orthographic);
  prog.set("u_view_dir_W", fv.forward_W);
  prog.set("u_key_dir_W", fv.key_dir_W);
  prog.set("u_fill_dir_W", fv.fill_dir_W);
  prog.set("u_shadow_map", 1);
  prog.set("u_color_map", 0);
  prog.set("u_light_view_proj", fv.light_view_proj);
  prog.set("u_shadow_texel", 1.0 / opt.shadow_map_size);
  prog.set("u_normal_offset", 1.5 * fv.shadow_texel_m);
}

void Renderer::Impl::setMeshUniforms(const SceneMesh& m, const gl::Program& prog,
                                     bool colour) const {
  prog.set("u_instanced", false);
  prog.set("u_model", m.T_WM);
  prog.set("u_normal_mat", Mat3(m.T_WM.topLeftCorner<3, 3>().inverse().transpose()));
  if (!colour) return;
  prog.set("u_color", Vec4(m.color.x(), m.color.y(), m.color.z(), m.opacity));
  prog.set("u_lit", m.lit);
  const bool use_scalar = m.vertex_scalar.size() > 0;
  prog.set("u_use_scalar", use_scalar);
  if (use_scalar) {
    prog.set("u_scalar_range", Vec2(m.scalar_min, m.scalar_max));
    glBindTexture(GL_TEXTURE_2D, color_maps[static_cast<int>(m.color_map)]);
  }
}

void Renderer::Impl::setIdentityModel(const gl::Program& prog) const {
  prog.set("u_instanced", false);
  prog.set("u_model", Mat4(Mat4::Identity()));
  prog.set("u_normal_mat", Mat3(Mat3::Identity()));
  prog.set("u_lit", true);
  prog.set("u_use_scalar", false);
}

void Renderer::Impl::drawOpaque(const gl::Program& prog, bool shadow_pass) {
  const Scene& scene = *scene_;
  const FrameGeometry& fg = *fg_;
  // Back faces of closed geometry are culled (instanced primitives and tubes are closed or
  // capped); meshes marked open are drawn two-sided. A mirroring T_WM flips the winding.
  glCullFace(GL_BACK);
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const SceneMesh& m = scene.meshes[i];
    if (m.opacity < 1.0) continue;
    if (m.closed)
      glEnable(GL_CULL_FACE);
    else
      glDisable(GL_CULL_FACE);
    glFrontFace(mirrors(m.T_WM) ? GL_CW : GL_CCW);
    setMeshUniforms(m, prog, !shadow_pass);
    const gl::Geometry& g = meshes_[i]->geometry;
    gl::drawElements(g, 0, g.index_count);
    if (!shadow_pass) stats.triangles += g.index_count / 3;
  }
  glEnable(GL_CULL_FACE);
  glFrontFace(GL_CCW);
  setIdentityModel(prog);
  for (const DynamicDraw& d : fg.tubes) {
    if (d.opacity < 1.0) continue;
    if (!shadow_pass) prog.set("u_color", Vec4(d.color.x(), d.color.y(), d.color.z(), 1.0));
    gl::drawElements(dynamic, d.first, d.count);
    if (!shadow_pass) stats.triangles += d.count / 3;
  }
  prog.set("u_instanced", true);
  for (int p = 0; p < kNumPrims; ++p) {
    const int n = static_cast<int>(fg.opaque[p].size());
    gl::drawInstanced(prims[p], instance_vbo, prim_first_[p], n);
    if (!shadow_pass) stats.triangles += static_cast<std::int64_t>(n) * prims[p].index_count / 3;
  }
  glDisable(GL_CULL_FACE);
}

void Renderer::Impl::drawGround(const gl::Program& prog) {
  const GroundGrid& g = scene_->ground;
  GeometryBuffer quad;
  const double cx = g.center_m.x(), cy = g.center_m.y(), s = g.half_size_m;
  for (const Vec2& c : {Vec2(-1, -1), Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1)})
    quad.addVertex(Vec3(cx + s * c.x(), cy + s * c.y(), 0.0), Vec3::UnitZ());
  quad.addTriangle(0, 1, 2);
  quad.addTriangle(0, 2, 3);
  gl::updateGeometry(quad, &ground);
  prog.set("u_center", g.center_m);
  prog.set("u_half_size", g.half_size_m);
  prog.set("u_spacing", g.spacing_m);
  prog.set("u_major_every", static_cast<double>(g.major_every));
  prog.set("u_ground_color", g.color);
  prog.set("u_line_color", g.line_color);
  prog.set("u_background", opt.background);
  // Push the ground back a little so feet and polygons lying on it win the depth test.
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.0f, 2.0f);
  gl::drawElements(ground, 0, ground.index_count);
  glDisable(GL_POLYGON_OFFSET_FILL);
  stats.triangles += 2;
}

void Renderer::Impl::drawTranslucent(const gl::Program& prog, const FrameView& fv) {
  const Scene& scene = *scene_;
  const FrameGeometry& fg = *fg_;
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);

  // Polygons first (they lie on the ground, behind everything else), back to front.
  setIdentityModel(prog);
  std::vector<const DynamicDraw*> polys;
  for (const DynamicDraw& d : fg.polygons) polys.push_back(&d);
  std::stable_sort(polys.begin(), polys.end(), [&](const DynamicDraw* a, const DynamicDraw* b) {
    return viewDepth(fv.view, a->center_W) > viewDepth(fv.view, b->center_W);
  });
  for (const DynamicDraw* d : polys) {
    prog.set("u_color", Vec4(d->color.x(), d->color.y(), d->color.z(), d->opacity));
    gl::drawElements(dynamic, d->first, d->count);
    stats.triangles += d->count / 3;
  }

  // Then meshes, tubes and primitives, sorted back to front by their centres.
  std::vector<TranslucentItem> items;
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const SceneMesh& m = scene.meshes[i];
    if (m.opacity >= 1.0 || m.opacity <= 0.0) continue;
    const Vec3 c = (m.T_WM * meshes_[i]->center_M.homogeneous()).head<3>();
    items.push_back({TranslucentItem::kMesh, static_cast<int>(i), viewDepth(fv.view, c)});
  }
  for (size_t i = 0; i < fg.tubes.size(); ++i)
    if (fg.tubes[i].opacity < 1.0)
      items.push_back(
          {TranslucentItem::kTube, static_cast<int>(i), viewDepth(fv.view, fg.tubes[i].center_W)});
  for (size_t i = 0; i < fg.translucent.size(); ++i)
    items.push_back({TranslucentItem::kInstance, static_cast<int>(i),
                     viewDepth(fv.view, fg.translucent_centers[i])});
  std::stable_sort(
      items.begin(), items.end(),
      [](const TranslucentItem& a, const TranslucentItem& b) { return a.depth > b.depth; });
  glEnable(GL_CULL_FACE);
  for (const TranslucentItem& it : items) {
    // Back faces first, then front faces: closed convex-ish shapes blend in the right order.
    for (GLenum cull : {GL_FRONT, GL_BACK}) {
      glCullFace(cull);
      if (it.kind == TranslucentItem::kMesh) {
        const SceneMesh& m = scene.meshes[it.index];
        glFrontFace(mirrors(m.T_WM) ? GL_CW : GL_CCW);
        setMeshUniforms(m, prog, true);
        const gl::Geometry& g = meshes_[it.index]->geometry;
        gl::drawElements(g, 0, g.index_count);
        if (cull == GL_BACK) stats.triangles += g.index_count / 3;
        glFrontFace(GL_CCW);
      } else if (it.kind == TranslucentItem::kTube) {
        const DynamicDraw& d = fg.tubes[it.index];
        setIdentityModel(prog);
        prog.set("u_color", Vec4(d.color.x(), d.color.y(), d.color.z(), d.opacity));
        gl::drawElements(dynamic, d.first, d.count);
        if (cull == GL_BACK) stats.triangles += d.count / 3;
      } else {
        const Prim p = fg.translucent[it.index].first;
        setIdentityModel(prog);
        prog.set("u_instanced", true);
        gl::drawInstanced(prims[p], instance_vbo, translucent_first_ + it.index, 1);
        if (cull == GL_BACK) stats.triangles += prims[p].index_count / 3;
      }
    }
  }
  glDisable(GL_CULL_FACE);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
}

void Renderer::Impl::drawColorBar(const Scene& scene) {
  const std::optional<ColorBarLegend> legend = colorBarLegend(scene, opt.width, opt.height);
  if (!legend || legend->x1 <= legend->x0 || legend->y1 <= legend->y0) return;
  const double w = opt.width, h = opt.height;
  // Pixel rectangle (y down) to NDC; t runs 0 at the bottom edge to 1 at the top edge.
  const auto quad = [&](double x0, double y0, double x1, double y1) {
    const float l = static_cast<float>(2.0 * x0 / w - 1.0),
                r = static_cast<float>(2.0 * x1 / w - 1.0);
    const float t = static_cast<float>(1.0 - 2.0 * y0 / h),
                b = static_cast<float>(1.0 - 2.0 * y1 / h);
    const float v[] = {l, b, 0.f, r, b, 0.f, r, t, 1.f, l, b, 0.f, r, t, 1.f, l, t, 1.f};
    glBindBuffer(GL_ARRAY_BUFFER, overlay_vbo);
    glBufferData(GL_ARRAY_BUFFER, sizeof(v), v, GL_STREAM_DRAW);
    glBindVertexArray(overlay_vao);
    glDrawArrays(GL_TRIANGLES, 0, 6);
    glBindVertexArray(0);
  };
  glDisable(GL_DEPTH_TEST);
  overlay_prog.use();
  overlay_prog.set("u_color_map", 0);
  overlay_prog.set("u_use_map", false);
  overlay_prog.set("u_color", Vec3(0.30, 0.31, 0.33));
  quad(legend->x0 - 1, legend->y0 - 1, legend->x1 + 1, legend->y1 + 1);
  overlay_prog.set("u_use_map", true);
  glBindTexture(GL_TEXTURE_2D, color_maps[static_cast<int>(legend->color_map)]);
  quad(legend->x0, legend->y0, legend->x1, legend->y1);
  glEnable(GL_DEPTH_TEST);
}

Renderer::Renderer(const RenderOptions& options, std::unique_ptr<RenderBackend> backend) {
  if (options.width < 1 || options.height < 1)
    throwBadInput("RenderOptions: width and height must be >= 1, got " +
                  std::to_string(options.width) + "x" + std::to_string(options.height));
  if (options.msaa_samples < 0 || options.msaa_samples > 64)
    throwBadInput("RenderOptions.msaa_samples must be in [0, 64], got " +
                  std::to_string(options.msaa_samples));
  if (options.shadow_map_size < 256 || options.shadow_map_size > 8192)
    throwBadInput("RenderOptions.shadow_map_size must be in [256, 8192], got " +
                  std::to_string(options.shadow_map_size));
  if (options.tune_malloc) {
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
  }
  if (!backend) backend = createOsMesaBackend();
  impl_ = std::make_unique<Impl>(options, std::move(backend));
}

Renderer::~Renderer() = default;

Image Renderer::render(const Scene& scene, const Camera& camera) {
  return impl_->render(scene, camera);
}

void Renderer::setSize(int width, int height) {
  if (width < 1 || height < 1)
    throwBadInput("Renderer::setSize: width and height must be >= 1, got " + std::to_string(width) +
                  "x" + std::to_string(height));
  impl_->opt.width = width;
  impl_->opt.height = height;
}

const RenderOptions& Renderer::options() const { return impl_->opt; }
const RenderStats& Renderer::lastStats() const { return impl_->stats; }
std::string Renderer::glRenderer() const { return impl_->backend->rendererString(); }
std::string Renderer::glVersion() const { return impl_->backend->versionString(); }

}  // namespace skinbot::report::render
