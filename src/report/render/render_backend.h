#pragma once
/// The window-system side of off-screen rendering: an OpenGL context with a single-sample
/// default framebuffer of a given size, and pixel readback. The renderer only talks to this
/// interface, so an EGL-surfaceless backend can replace OSMesa (removed in Mesa 25.1) without
/// touching the drawing code. No OpenGL headers here.
#include <memory>
#include <string>

#include "report/image.h"

namespace skinbot::report::render {

class RenderBackend {
 public:
  virtual ~RenderBackend() = default;

  /// Makes the context current on the calling thread with a width x height RGBA8 default
  /// framebuffer (created or resized as needed; contents undefined after a resize).
  /// Throws Error(kBadInput) for sizes < 1 or above the implementation's limit, Error(kInternal)
  /// if the context cannot be made current.
  virtual void makeCurrent(int width, int height) = 0;

  /// Name of the framebuffer object that stands for the default framebuffer (0 for OSMesa; a
  /// surfaceless EGL backend would return its own FBO). Valid after makeCurrent.
  [[nodiscard]] virtual unsigned defaultFramebuffer() const = 0;

  /// Finishes all GL work and returns the default framebuffer as 8-bit RGB, top row first
  /// (alpha dropped). Precondition: makeCurrent was called.
  virtual Image readPixels() = 0;

  /// GL_RENDERER and GL_VERSION of the context (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)" and
  /// "4.5 (Core Profile) Mesa 22.3.6"); golden images must record both.
  [[nodiscard]] virtual std::string rendererString() const = 0;
  [[nodiscard]] virtual std::string versionString() const = 0;
};

/// Creates an OSMesa context, asking for OpenGL 3.3 core; if that fails it falls back to a
/// compatibility context (with a log::warn) and the renderer uses its core subset.
/// Throws Error(kInternal) when no context can be created at all.
std::unique_ptr<RenderBackend> createOsMesaBackend();

}  // namespace skinbot::report::render
