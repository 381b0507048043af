#include "app/render/gl_check.h"

#include <cstdio>
#include <stdexcept>
#include <vector>

namespace cot::render {
namespace {

const char* gl_error_name(GLenum error) {
  switch (error) {
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    default:
      return "unknown OpenGL error";
  }
}

// The compiler's or linker's log of a shader or program: `get_parameter` and
// `get_log` are glGetShaderiv and glGetShaderInfoLog, or their program twins.
std::string info_log(GLuint object, PFNGLGETSHADERIVPROC get_parameter, PFNGLGETSHADERINFOLOGPROC get_log) {
  GLint length = 0;
  get_parameter(object, GL_INFO_LOG_LENGTH, &length);
  std::vector<char> log(static_cast<std::size_t>(length) + 1, '\0');
  get_log(object, length, nullptr, log.data());
  return log.data();
}

GlShader compile_shader(const char* name, GLenum stage, const std::string& source) {
  GlShader shader(glCreateShader(stage));
  if (!shader) throw std::runtime_error(std::string(name) + ": glCreateShader failed");
  const char* text = source.c_str();
  glShaderSource(shader.get(), 1, &text, nullptr);
  glCompileShader(shader.get());
  GLint ok = GL_FALSE;
  glGetShaderiv(shader.get(), GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE)
    throw std::runtime_error(std::string(name) + (stage == GL_VERTEX_SHADER ? " vertex" : " fragment") +
                             " shader does not compile: " + info_log(shader.get(), glGetShaderiv, glGetShaderInfoLog));
  return shader;
}

}  // namespace

void check_gl(const char* what) {
  const GLenum error = glGetError();
  if (error == GL_NO_ERROR) return;
  char code[16];
  std::snprintf(code, sizeof code, "0x%04X", error);
  throw std::runtime_error(std::string("OpenGL error after ") + what + ": " + gl_error_name(error) + " (" + code + ")");
}

GlProgram link_program(const char* name, const std::string& vertex_source, const std::string& fragment_source) {
  const GlShader vertex = compile_shader(name, GL_VERTEX_SHADER, vertex_source);
  const GlShader fragment = compile_shader(name, GL_FRAGMENT_SHADER, fragment_source);
  GlProgram program(glCreateProgram());
  if (!program) throw std::runtime_error(std::string(name) + ": glCreateProgram failed");
  glAttachShader(program.get(), vertex.get());
  glAttachShader(program.get(), fragment.get());
  glLinkProgram(program.get());
  GLint ok = GL_FALSE;
  glGetProgramiv(program.get(), GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE)
    throw std::runtime_error(std::string(name) +
                             " program does not link: " + info_log(program.get(), glGetProgramiv, glGetProgramInfoLog));
  check_gl(name);
  return program;
}

GLint uniform_location(GLuint program, const char* program_name, const char* uniform) {
  const GLint location = glGetUniformLocation(program, uniform);
  if (location < 0) throw std::runtime_error(std::string(program_name) + " program has no uniform " + uniform);
  return location;
}

}  // namespace cot::render
