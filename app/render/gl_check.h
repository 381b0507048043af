#pragma once
// Small helpers that turn OpenGL failures into exceptions naming the call
// and the error value.

#include <string>

#include "app/render/gl.h"
#include "app/render/gl_object.h"

namespace cot::render {

// @throws std::runtime_error "OpenGL error after <what>: GL_INVALID_VALUE (0x0501)"
// when glGetError() reports anything.
void check_gl(const char* what);

// Compiles and links a program from GLSL sources.
// @throws std::runtime_error with the compiler's or linker's log.
GlProgram link_program(const char* name, const std::string& vertex_source, const std::string& fragment_source);

// Looks up a uniform that the program must have.
// @throws std::runtime_error naming the program and the uniform.
GLint uniform_location(GLuint program, const char* program_name, const char* uniform);

}  // namespace cot::render
