#pragma once
/// Thin wrappers over the OpenGL objects the renderer uses (programs, vertex arrays, buffers),
/// declared without GL headers (GL names are plain unsigned ints). Every function requires the
/// renderer's context to be current on the calling thread.
#include <string>
#include <unordered_map>

#include "core/types.h"
#include "report/render/render_geometry.h"

namespace skinbot::report::render::gl {

/// A linked GLSL program with cached uniform locations.
class Program {
 public:
  Program() = default;
  /// Compiles and links; throws Error(kInternal) with the driver's log on failure.
  Program(const char* vertex_src, const char* fragment_src, const std::string& name);
  ~Program();
  Program(Program&& other) noexcept;
  Program& operator=(Program&& other) noexcept;
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;

  void use() const;
  /// Uniform setters (the program must be in use; unknown names are ignored, as GL does).
  void set(const char* name, bool v) const;
  void set(const char* name, int v) const;
  void set(const char* name, double v) const;
  void set(const char* name, const Vec2& v) const;
  void set(const char* name, const Vec3& v) const;
  void set(const char* name, const Vec4& v) const;
  void set(const char* name, const Mat3& m) const;
  void set(const char* name, const Mat4& m) const;

 private:
  int location(const char* name) const;
  unsigned id_ = 0;
  mutable std::unordered_map<std::string, int> locations_;
};

/// Vertex array + vertex/index buffers holding GeometryBuffer data (attributes 0-2).
struct Geometry {
  unsigned vao = 0, vbo = 0, ibo = 0;
  int index_count = 0;
  bool instanced = false;  ///< attributes 3-7 read per instance from the instance buffer
};

/// Creates a Geometry and uploads `data` (usage: static when `dynamic` is false). With
/// `instanced`, attributes 3-7 are enabled with divisor 1 (pointers set by drawInstanced).
Geometry createGeometry(const GeometryBuffer& data, bool instanced, bool dynamic);
/// Replaces the contents of a dynamic Geometry.
void updateGeometry(const GeometryBuffer& data, Geometry* geometry);
void destroyGeometry(Geometry* geometry);

/// Draws `count` indices starting at index `first` (triangles).
void drawElements(const Geometry& geometry, int first, int count);
/// Draws `instance_count` instances of `geometry`, reading per-instance data (16 floats of
/// column-major model matrix, then 4 floats of RGBA) from `instance_vbo` starting at instance
/// `first_instance`.
void drawInstanced(const Geometry& geometry, unsigned instance_vbo, int first_instance,
                   int instance_count);

/// Throws Error(kInternal) naming `where` and the GL error code if one is pending.
void checkError(const char* where);

}  // namespace skinbot::report::render::gl
