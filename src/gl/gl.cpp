// Run-time loading of the GL functions listed in gl.hpp.
#include "gl/gl.hpp"

#include <string>

namespace cardan::gl {

#define CARDAN_GL_DEFINE(type, name) type name = nullptr;
CARDAN_GL_FUNCTIONS(CARDAN_GL_DEFINE)
#undef CARDAN_GL_DEFINE

// Looks up every function by its gl-prefixed name.
void load_functions(GetProcAddress get) {
#define CARDAN_GL_LOAD(type, name)                                                  \
  name = reinterpret_cast<type>(get("gl" #name));                                   \
  if (name == nullptr) throw GlError("OpenGL function gl" #name " is not available");
  CARDAN_GL_FUNCTIONS(CARDAN_GL_LOAD)
#undef CARDAN_GL_LOAD
}

namespace {
// The symbolic name of a glGetError code.
const char* error_name(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    default: return "unknown GL error";
  }
}
}  // namespace

void check_error(const char* what) {
  const GLenum e = GetError();
  if (e != GL_NO_ERROR) {
    // Drain the queue so the next check starts clean.
    while (GetError() != GL_NO_ERROR) {
    }
    throw GlError(std::string(what) + ": " + error_name(e));
  }
}

}  // namespace cardan::gl
