// OSMesa implementation of RenderBackend. The gl* entry points are exported by libOSMesa on
// Debian 12, so no loader is needed.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <cstring>
#include <vector>

#include "core/error.h"
#include "core/log.h"
#include "report/render/render_backend.h"

namespace skinbot::report::render {
namespace {

std::string glString(GLenum name) {
  const auto* s = reinterpret_cast<const char*>(glGetString(name));
  return s ? std::string(s) : std::string("(unknown)");
}

class OsMesaBackend final : public RenderBackend {
 public:
  OsMesaBackend() {
    const int core_attribs[] = {OSMESA_FORMAT,
                                OSMESA_RGBA,
                                OSMESA_DEPTH_BITS,
                                24,
                                OSMESA_STENCIL_BITS,
                                0,
                                OSMESA_ACCUM_BITS,
                                0,
                                OSMESA_PROFILE,
                                OSMESA_CORE_PROFILE,
                                OSMESA_CONTEXT_MAJOR_VERSION,
                                3,
                                OSMESA_CONTEXT_MINOR_VERSION,
                                3,
                                0};
    ctx_ = OSMesaCreateContextAttribs(core_attribs, nullptr);
    if (!ctx_) {
      log::warn(
          "OSMesa: could not create an OpenGL 3.3 core context; falling back to a "
          "compatibility context");
      const int compat_attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, 0};
      ctx_ = OSMesaCreateContextAttribs(compat_attribs, nullptr);
    }
    if (!ctx_) throwInternal("OSMesa: cannot create an OpenGL context (is libosmesa6 installed?)");
    makeCurrent(1, 1);
    renderer_ = glString(GL_RENDERER);
    version_ = glString(GL_VERSION);
  }

  ~OsMesaBackend() override {
    if (ctx_) OSMesaDestroyContext(ctx_);
  }

  OsMesaBackend(const OsMesaBackend&) = delete;
  OsMesaBackend& operator=(const OsMesaBackend&) = delete;

  void makeCurrent(int width, int height) override {
    GLint max_w = 0, max_h = 0;
    OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &max_w);
    OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &max_h);
    if (width < 1 || height < 1 || (max_w > 0 && width > max_w) || (max_h > 0 && height > max_h))
      throwBadInput("render size " + std::to_string(width) + "x" + std::to_string(height) +
                    " is out of range (expected 1.." + std::to_string(max_w) + " x 1.." +
                    std::to_string(max_h) + ")");
    const size_t bytes = static_cast<size_t>(width) * height * 4;
    if (buffer_.size() != bytes) buffer_.assign(bytes, 0);
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, width, height))
      throwInternal("OSMesaMakeCurrent failed for a " + std::to_string(width) + "x" +
                    std::to_string(height) + " buffer");
    width_ = width;
    height_ = height;
  }

  [[nodiscard]] unsigned defaultFramebuffer() const override { return 0; }

  Image readPixels() override {
    if (width_ == 0) throwInternal("RenderBackend::readPixels called before makeCurrent");
    glFinish();
    Image img(width_, height_, 0);
    // OSMesa stores rows bottom-up (OSMESA_Y_UP = 1): flip while dropping alpha.
    for (int y = 0; y < height_; ++y) {
      const std::uint8_t* src = buffer_.data() + static_cast<size_t>(height_ - 1 - y) * width_ * 4;
      std::uint8_t* dst = img.at(0, y);
      for (int x = 0; x < width_; ++x) {
        dst[3 * x + 0] = src[4 * x + 0];
        dst[3 * x + 1] = src[4 * x + 1];
        dst[3 * x + 2] = src[4 * x + 2];
      }
    }
    return img;
  }

  [[nodiscard]] std::string rendererString() const override { return renderer_; }
  [[nodiscard]] std::string versionString() const override { return version_; }

 private:
  OSMesaContext ctx_ = nullptr;
  std::vector<std::uint8_t> buffer_;
  int width_ = 0, height_ = 0;
  std::string renderer_, version_;
};

}  // namespace

std::unique_ptr<RenderBackend> createOsMesaBackend() { return std::make_unique<OsMesaBackend>(); }

}  // namespace skinbot::report::render
