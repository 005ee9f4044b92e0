// Inside cardan_gl: the platform APIs that create a context (egl.cpp, osmesa.cpp), as context.cpp
// sees them. Each is compiled only when CMake found it (CARDAN_GL_EGL, CARDAN_GL_OSMESA).
#pragma once

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include "gl/gl.hpp"

namespace cardan::gl::detail {

// One created context of one platform API.
class Platform {
 public:
  virtual ~Platform() = default;
  // Makes the context current on the calling thread; throws GlError.
  virtual void make_current() = 0;
  // The get-proc-address of this platform, for load_functions.
  virtual GetProcAddress loader() const = 0;
  // "egl-surfaceless", "egl-device" or "osmesa" (ContextInfo::backend).
  virtual const char* name() const = 0;
};

// Why a platform gave no context; the text goes into Context's error.
class Unavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Called with a new context current: "" accepts it, anything else is why not (e.g. the renderer
// is not llvmpipe); a rejected context is destroyed and the next way is tried.
using Accept = std::function<std::string(Platform&)>;

// A 4.5 core context through EGL, current on this thread and accepted by `accept`: the surfaceless
// platform, then the device platform's software device. Throws Unavailable naming each failure.
std::unique_ptr<Platform> open_egl(const Accept& accept);

// A 4.5 core context through OSMesa, current on this thread and accepted by `accept`; throws
// Unavailable.
std::unique_ptr<Platform> open_osmesa(const Accept& accept);

}  // namespace cardan::gl::detail
