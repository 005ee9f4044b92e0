// The OSMesa backend of gl::Context: a core-profile 4.5 context made current on a 4x4 dummy
// buffer (never drawn to; rendering goes to framebuffer objects).
#include "gl/context.hpp"

#include <array>
#include <cstdint>
#include <string>

// gl.hpp (glcorearb.h) before osmesa.h (gl.h): the other order hides the GL 1.x typedefs.
#include "gl/gl.hpp"

#include <GL/osmesa.h>

namespace cardan::gl {

struct Context::Impl {
  OSMesaContext ctx = nullptr;
  std::array<std::uint8_t, 4 * 4 * 4> dummy{};
};

namespace {
// GL string query that tolerates a null answer.
std::string gl_string(GLenum name) {
  const GLubyte* s = GetString(name);
  return s ? reinterpret_cast<const char*>(s) : "";
}

// OSMesaGetProcAddress with the loader's signature.
ProcAddress osmesa_proc(const char* name) { return reinterpret_cast<ProcAddress>(OSMesaGetProcAddress(name)); }
}  // namespace

Context::Context() : impl_(std::make_unique<Impl>()) {
  // No depth/stencil/accum in the dummy buffer: the framebuffer objects carry their own.
  const int attribs[] = {OSMESA_FORMAT,        OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,    0,
                         OSMESA_STENCIL_BITS,  0,
                         OSMESA_ACCUM_BITS,    0,
                         OSMESA_PROFILE,       OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 4,
                         OSMESA_CONTEXT_MINOR_VERSION, 5,
                         0};
  impl_->ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (impl_->ctx == nullptr)
    throw GlError("OSMesaCreateContextAttribs failed: no OpenGL 4.5 core profile (needs Mesa's llvmpipe)");
  make_current();
  load_functions(osmesa_proc);
  info_.backend = "osmesa";
  info_.vendor = gl_string(GL_VENDOR);
  info_.renderer = gl_string(GL_RENDERER);
  info_.version = gl_string(GL_VERSION);
  info_.glsl_version = gl_string(GL_SHADING_LANGUAGE_VERSION);
  GetIntegerv(GL_MAX_SAMPLES, &info_.max_samples);
  GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &info_.max_renderbuffer_size);
  GLint dims[2] = {0, 0};
  GetIntegerv(GL_MAX_VIEWPORT_DIMS, dims);
  info_.max_viewport_width = dims[0];
  info_.max_viewport_height = dims[1];
  check_error("querying the new OpenGL context");
}

Context::~Context() {
  if (impl_ && impl_->ctx) OSMesaDestroyContext(impl_->ctx);
}

void Context::make_current() const {
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->dummy.data(), GL_UNSIGNED_BYTE, 4, 4))
    throw GlError("OSMesaMakeCurrent failed");
}

}  // namespace cardan::gl
