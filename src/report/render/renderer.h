#pragma once
/// Off-screen OpenGL 3.3 core renderer for report figures and videos: Blinn-Phong shading with
/// a shadow-casting key light and a camera-relative fill light, a procedural ground grid,
/// alpha-blended translucent geometry, multisampling, 8-bit RGB output. Deterministic: the same
/// scene and camera give byte-identical pixels, also from a new Renderer (for a given GL
/// implementation — record glRenderer() and glVersion() next to golden images).
/// No OpenGL headers here (pimpl).
#include <cstdint>
#include <memory>
#include <string>

#include "core/types.h"
#include "report/image.h"
#include "report/render/camera.h"
#include "report/render/render_backend.h"
#include "report/render/scene.h"

namespace skinbot::report::render {

/// Image and quality settings.
struct RenderOptions {
  int width = 1280;      ///< pixels, >= 1
  int height = 720;      ///< pixels, >= 1
  int msaa_samples = 4;  ///< 0 or 1: no multisampling; otherwise clamped to GL_MAX_SAMPLES
  Vec3 background = Vec3(0.97, 0.975, 0.98);  ///< sRGB in [0, 1]
  bool shadows = true;                        ///< key-light shadow map for opaque geometry
  int shadow_map_size = 2048;                 ///< shadow map side in texels, in [256, 8192]
  /// Process-wide glibc malloc tuning (mallopt: keep up to 256 MiB of freed memory, mmap only
  /// blocks >= 32 MiB), applied when a Renderer is created. llvmpipe allocates and frees
  /// megabytes of vertex/bin buffers per draw; with the defaults glibc hands them back to the
  /// kernel every frame and the page faults made 720p frames about 3x slower on this VM.
  bool tune_malloc = true;
};

/// What the last render() did (for tests and timing reports).
struct RenderStats {
  int meshes_uploaded = 0;     ///< scene meshes whose geometry was (re)uploaded this frame
  int meshes_reused = 0;       ///< scene meshes drawn from the geometry cache
  std::int64_t triangles = 0;  ///< triangles drawn in the colour pass (all items)
  double seconds = 0.0;        ///< wall time of render(), including readback
};

/// Owns one GL context. Not thread-safe: use one Renderer per thread (each call makes its
/// context current on the calling thread).
class Renderer {
 public:
  /// Creates the GL context through `backend` (nullptr: createOsMesaBackend()).
  /// Throws Error(kBadInput) for invalid options, Error(kInternal) when GL setup fails.
  explicit Renderer(const RenderOptions& options = {},
                    std::unique_ptr<RenderBackend> backend = nullptr);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders `scene` seen by `camera` into an options().width x options().height RGB image.
  /// Static geometry is cached by content: a mesh whose vertices, faces and scalars did not
  /// change since an earlier frame is not uploaded again (entries unused for 8 frames are
  /// dropped). Throws Error(kBadInput) for an invalid scene (see validateScene) or camera.
  Image render(const Scene& scene, const Camera& camera);

  /// Changes the output size (>= 1 each; framebuffers are resized on the next render).
  void setSize(int width, int height);

  [[nodiscard]] const RenderOptions& options() const;
  [[nodiscard]] const RenderStats& lastStats() const;
  /// GL_RENDERER and GL_VERSION strings of the context.
  [[nodiscard]] std::string glRenderer() const;
  [[nodiscard]] std::string glVersion() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace skinbot::report::render
