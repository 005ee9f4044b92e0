// The OSMesa backend of gl::Context (platform.hpp): a core-profile 4.5 context made current on a
// 4x4 dummy buffer (never drawn to; rendering goes to framebuffer objects). OSMesa is always
// Mesa's software rasterizer (llvmpipe, or softpipe when GALLIUM_DRIVER says so).

// gl.hpp (glcorearb.h) before osmesa.h (gl.h): the other order hides the GL 1.x typedefs.
#include "gl/platform.hpp"

#include <GL/osmesa.h>

#include <array>
#include <cstdint>

namespace cardan::gl::detail {
namespace {

// OSMesaGetProcAddress with the loader's signature.
ProcAddress osmesa_proc(const char* name) { return reinterpret_cast<ProcAddress>(OSMesaGetProcAddress(name)); }

class OsmesaContext final : public Platform {
 public:
  explicit OsmesaContext(OSMesaContext context) : context_(context) {}
  ~OsmesaContext() override { OSMesaDestroyContext(context_); }
  void make_current() override {
    if (!OSMesaMakeCurrent(context_, dummy_.data(), GL_UNSIGNED_BYTE, 4, 4)) throw GlError("OSMesaMakeCurrent failed");
  }
  GetProcAddress loader() const override { return osmesa_proc; }
  const char* name() const override { return "osmesa"; }

 private:
  OSMesaContext context_;
  std::array<std::uint8_t, 4 * 4 * 4> dummy_{};
};

}  // namespace

std::unique_ptr<Platform> open_osmesa(const Accept& accept) {
  // No depth/stencil/accum in the dummy buffer: the framebuffer objects carry their own.
  const int attribs[] = {OSMESA_FORMAT,        OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,    0,
                         OSMESA_STENCIL_BITS,  0,
                         OSMESA_ACCUM_BITS,    0,
                         OSMESA_PROFILE,       OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 4,
                         OSMESA_CONTEXT_MINOR_VERSION, 5,
                         0};
  const OSMesaContext context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (context == nullptr) throw Unavailable("OSMesaCreateContextAttribs failed: no OpenGL 4.5 core profile");
  auto result = std::make_unique<OsmesaContext>(context);
  try {
    result->make_current();
  } catch (const GlError& e) {
    throw Unavailable(e.what());
  }
  if (const std::string why = accept(*result); !why.empty()) throw Unavailable(why);
  return result;
}

}  // namespace cardan::gl::detail
