#include "report/render/render_gl.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "core/error.h"

namespace skinbot::report::render::gl {
namespace {

constexpr GLsizei kVertexStride = GeometryBuffer::kFloatsPerVertex * sizeof(float);
constexpr GLsizei kInstanceStride = 20 * sizeof(float);

GLuint compileShader(GLenum type, const char* src, const std::string& name) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = GL_FALSE;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint len = 0;
    glGetShaderiv(s, GL_INFO_LOG_LENGTH, &len);
    std::string log(static_cast<size_t>(std::max(len, 1)), '\0');
    glGetShaderInfoLog(s, len, nullptr, log.data());
    glDeleteShader(s);
    throwInternal("renderer: cannot compile the " +
                  std::string(type == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                  " shader of program '" + name + "': " + log);
  }
  return s;
}

void* byteOffset(size_t bytes) { return reinterpret_cast<void*>(bytes); }

}  // namespace

Program::Program(const char* vertex_src, const char* fragment_src, const std::string& name) {
  const GLuint vs = compileShader(GL_VERTEX_SHADER, vertex_src, name);
  GLuint fs = 0;
  try {
    fs = compileShader(GL_FRAGMENT_SHADER, fragment_src, name);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  id_ = glCreateProgram();
  glAttachShader(id_, vs);
  glAttachShader(id_, fs);
  glLinkProgram(id_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(id_, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint len = 0;
    glGetProgramiv(id_, GL_INFO_LOG_LENGTH, &len);
    std::string log(static_cast<size_t>(std::max(len, 1)), '\0');
    glGetProgramInfoLog(id_, len, nullptr, log.data());
    glDeleteProgram(id_);
    id_ = 0;
    throwInternal("renderer: cannot link program '" + name + "': " + log);
  }
}

Program::~Program() {
  if (id_) glDeleteProgram(id_);
}

Program::Program(Program&& other) noexcept
    : id_(other.id_), locations_(std::move(other.locations_)) {
  other.id_ = 0;
}

Program& Program::operator=(Program&& other) noexcept {
  if (this != &other) {
    if (id_) glDeleteProgram(id_);
    id_ = other.id_;
    locations_ = std::move(other.locations_);
    other.id_ = 0;
  }
  return *this;
}

void Program::use() const { glUseProgram(id_); }

int Program::location(const char* name) const {
  auto it = locations_.find(name);
  if (it != locations_.end()) return it->second;
  const GLint loc = glGetUniformLocation(id_, name);
  locations_.emplace(name, loc);
  return loc;
}

void Program::set(const char* name, bool v) const { glUniform1i(location(name), v ? 1 : 0); }
void Program::set(const char* name, int v) const { glUniform1i(location(name), v); }
void Program::set(const char* name, double v) const {
  glUniform1f(location(name), static_cast<float>(v));
}
void Program::set(const char* name, const Vec2& v) const {
  glUniform2f(location(name), static_cast<float>(v.x()), static_cast<float>(v.y()));
}
void Program::set(const char* name, const Vec3& v) const {
  glUniform3f(location(name), static_cast<float>(v.x()), static_cast<float>(v.y()),
              static_cast<float>(v.z()));
}
void Program::set(const char* name, const Vec4& v) const {
  glUniform4f(location(name), static_cast<float>(v.x()), static_cast<float>(v.y()),
              static_cast<float>(v.z()), static_cast<float>(v.w()));
}
void Program::set(const char* name, const Mat3& m) const {
  const Eigen::Matrix3f f = m.cast<float>();  // column-major, as GL expects
  glUniformMatrix3fv(location(name), 1, GL_FALSE, f.data());
}
void Program::set(const char* name, const Mat4& m) const {
  const Eigen::Matrix4f f = m.cast<float>();
  glUniformMatrix4fv(location(name), 1, GL_FALSE, f.data());
}

Geometry createGeometry(const GeometryBuffer& data, bool instanced, bool dynamic) {
  Geometry g;
  g.instanced = instanced;
  glGenVertexArrays(1, &g.vao);
  glGenBuffers(1, &g.vbo);
  glGenBuffers(1, &g.ibo);
  glBindVertexArray(g.vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, kVertexStride, byteOffset(0));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, kVertexStride, byteOffset(3 * sizeof(float)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, kVertexStride, byteOffset(6 * sizeof(float)));
  if (instanced)
    for (GLuint a = 3; a <= 7; ++a) {
      glEnableVertexAttribArray(a);
      glVertexAttribDivisor(a, 1);
    }
  glBindVertexArray(0);
  const GLenum usage = dynamic ? GL_STREAM_DRAW : GL_STATIC_DRAW;
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.vertices.size() * sizeof(float)),
               data.vertices.empty() ? nullptr : data.vertices.data(), usage);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(data.indices.size() * sizeof(std::uint32_t)),
               data.indices.empty() ? nullptr : data.indices.data(), usage);
  g.index_count = static_cast<int>(data.indices.size());
  return g;
}

void updateGeometry(const GeometryBuffer& data, Geometry* g) {
  glBindBuffer(GL_ARRAY_BUFFER, g->vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.vertices.size() * sizeof(float)),
               data.vertices.empty() ? nullptr : data.vertices.data(), GL_STREAM_DRAW);
  glBindVertexArray(g->vao);  // the element buffer binding is part of the VAO
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g->ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(data.indices.size() * sizeof(std::uint32_t)),
               data.indices.empty() ? nullptr : data.indices.data(), GL_STREAM_DRAW);
  glBindVertexArray(0);
  g->index_count = static_cast<int>(data.indices.size());
}

void destroyGeometry(Geometry* g) {
  if (g->vao) glDeleteVertexArrays(1, &g->vao);
  if (g->vbo) glDeleteBuffers(1, &g->vbo);
  if (g->ibo) glDeleteBuffers(1, &g->ibo);
  *g = Geometry{};
}

void drawElements(const Geometry& g, int first, int count) {
  if (count <= 0) return;
  glBindVertexArray(g.vao);
  glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT,
                 byteOffset(static_cast<size_t>(first) * sizeof(std::uint32_t)));
  glBindVertexArray(0);
}

void drawInstanced(const Geometry& g, unsigned instance_vbo, int first_instance,
                   int instance_count) {
  if (instance_count <= 0) return;
  glBindVertexArray(g.vao);
  glBindBuffer(GL_ARRAY_BUFFER, instance_vbo);
  const size_t base = static_cast<size_t>(first_instance) * kInstanceStride;
  for (GLuint c = 0; c < 4; ++c)
    glVertexAttribPointer(3 + c, 4, GL_FLOAT, GL_FALSE, kInstanceStride,
                          byteOffset(base + c * 4 * sizeof(float)));
  glVertexAttribPointer(7, 4, GL_FLOAT, GL_FALSE, kInstanceStride,
                        byteOffset(base + 16 * sizeof(float)));
  glDrawElementsInstanced(GL_TRIANGLES, g.index_count, GL_UNSIGNED_INT, nullptr, instance_count);
  glBindVertexArray(0);
}

void checkError(const char* where) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) {
    char code[16];
    std::snprintf(code, sizeof(code), "0x%04x", static_cast<unsigned>(e));
    throwInternal(std::string("renderer: OpenGL error ") + code + " during " + where);
  }
}

}  // namespace skinbot::report::render::gl
