#pragma once
// The OpenGL 3.3 core API with its prototypes: libOpenGL (GLVND) exports every core
// entry point, so no loader is needed. Private to render.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <cstdint>
#include <string>

namespace tako::render::gl {

/// Compiles and links a program from two sources; on failure `error` says which stage and why.
GLuint buildProgram(const char* label, const char* vertexSource, const char* fragmentSource, std::string& error);
/// The byte offset `bytes` as the pointer argument glVertexAttribPointer takes.
inline const void* offset(std::size_t bytes) { return reinterpret_cast<const void*>(bytes); }
/// A name for a glGetError code.
const char* errorName(GLenum code);

}  // namespace tako::render::gl
