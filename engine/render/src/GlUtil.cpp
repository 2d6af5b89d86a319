#include "Gl.h"

#include <vector>

namespace tako::render::gl {
namespace {

GLuint compile(GLenum stage, const char* source, std::string& log) {
  const GLuint shader = glCreateShader(stage);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok == GL_TRUE) return shader;
  GLint length = 0;
  glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
  std::vector<char> text(static_cast<std::size_t>(length > 0 ? length : 1), '\0');
  glGetShaderInfoLog(shader, static_cast<GLsizei>(text.size()), nullptr, text.data());
  log = text.data();
  glDeleteShader(shader);
  return 0;
}

}  // namespace

GLuint buildProgram(const char* label, const char* vertexSource, const char* fragmentSource, std::string& error) {
  std::string log;
  const GLuint vs = compile(GL_VERTEX_SHADER, vertexSource, log);
  if (vs == 0) {
    error = std::string(label) + " vertex shader: " + log;
    return 0;
  }
  const GLuint fs = compile(GL_FRAGMENT_SHADER, fragmentSource, log);
  if (fs == 0) {
    glDeleteShader(vs);
    error = std::string(label) + " fragment shader: " + log;
    return 0;
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok == GL_TRUE) return program;
  GLint length = 0;
  glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
  std::vector<char> text(static_cast<std::size_t>(length > 0 ? length : 1), '\0');
  glGetProgramInfoLog(program, static_cast<GLsizei>(text.size()), nullptr, text.data());
  error = std::string(label) + " link: " + text.data();
  glDeleteProgram(program);
  return 0;
}

const char* errorName(GLenum code) {
  switch (code) {
    case GL_NO_ERROR: return "GL_NO_ERROR";
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    default: return "GL error";
  }
}

}  // namespace tako::render::gl
