#pragma once
// OpenGL objects as move-only owners: each deletes its object when it goes
// out of scope, so a constructor that throws half-way (a shader that does
// not compile, a framebuffer that is incomplete) leaks nothing, and no
// object can be deleted twice. Deleting needs the context that made the
// object (or one sharing with it) current, as every GL call does.
//
//   GlBuffer vbo = make_buffer();
//   glBindBuffer(GL_ARRAY_BUFFER, vbo.get());

#include <utility>

#include "app/render/gl.h"

namespace cot::render {

template <typename Handle, void (*Delete)(Handle)>
class GlObject {
 public:
  GlObject() = default;
  explicit GlObject(Handle handle) : handle_(handle) {}
  ~GlObject() { reset(); }
  GlObject(GlObject&& other) noexcept : handle_(std::exchange(other.handle_, Handle{})) {}
  GlObject& operator=(GlObject&& other) noexcept {
    if (this != &other) {
      reset();
      handle_ = std::exchange(other.handle_, Handle{});
    }
    return *this;
  }
  GlObject(const GlObject&) = delete;
  GlObject& operator=(const GlObject&) = delete;

  Handle get() const { return handle_; }
  explicit operator bool() const { return handle_ != Handle{}; }
  // Deletes the object now; empty afterwards.
  void reset() {
    if (handle_ != Handle{}) Delete(std::exchange(handle_, Handle{}));
  }

 private:
  Handle handle_{};
};

namespace gl_delete {
inline void buffer(GLuint id) { glDeleteBuffers(1, &id); }
inline void vertex_array(GLuint id) { glDeleteVertexArrays(1, &id); }
inline void framebuffer(GLuint id) { glDeleteFramebuffers(1, &id); }
inline void renderbuffer(GLuint id) { glDeleteRenderbuffers(1, &id); }
inline void program(GLuint id) { glDeleteProgram(id); }
inline void shader(GLuint id) { glDeleteShader(id); }
inline void sync(GLsync fence) { glDeleteSync(fence); }
}  // namespace gl_delete

using GlBuffer = GlObject<GLuint, gl_delete::buffer>;
using GlVertexArray = GlObject<GLuint, gl_delete::vertex_array>;
using GlFramebuffer = GlObject<GLuint, gl_delete::framebuffer>;
using GlRenderbuffer = GlObject<GLuint, gl_delete::renderbuffer>;
using GlProgram = GlObject<GLuint, gl_delete::program>;
using GlShader = GlObject<GLuint, gl_delete::shader>;
using GlFence = GlObject<GLsync, gl_delete::sync>;

// New, empty objects (glGen*).
template <typename Object, void (*Generate)(GLsizei, GLuint*)>
Object generate_object() {
  GLuint id = 0;
  Generate(1, &id);
  return Object(id);
}
inline GlBuffer make_buffer() { return generate_object<GlBuffer, glGenBuffers>(); }
inline GlVertexArray make_vertex_array() { return generate_object<GlVertexArray, glGenVertexArrays>(); }
inline GlFramebuffer make_framebuffer() { return generate_object<GlFramebuffer, glGenFramebuffers>(); }
inline GlRenderbuffer make_renderbuffer() { return generate_object<GlRenderbuffer, glGenRenderbuffers>(); }

}  // namespace cot::render
