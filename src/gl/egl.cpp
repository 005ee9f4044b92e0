// The EGL backend of gl::Context (platform.hpp): Mesa's llvmpipe without a window system, OSMesa's
// successor (Mesa 25.1 removed OSMesa).
//
// How a context is made, in order:
//  1. libEGL must offer EGL_EXT_platform_base (eglGetPlatformDisplayEXT).
//  2. The surfaceless platform (EGL_MESA_platform_surfaceless). Mesa takes a GPU's render node when
//     it can open one (unless LIBGL_ALWAYS_SOFTWARE is set), else its software rasterizer; a GPU's
//     context is refused by the caller's Accept (the renderer is not llvmpipe), so:
//  3. the device platform (EGL_EXT_platform_device): of the devices eglQueryDevicesEXT lists, the
//     one with EGL_MESA_device_software, which is always Mesa's software rasterizer.
//  On the display: eglInitialize; EGL_KHR_surfaceless_context (current without a surface) and
//  EGL_KHR_no_config_context (no config: nothing draws to a default framebuffer);
//  eglBindAPI(EGL_OPENGL_API); eglCreateContext for 4.5 core; eglMakeCurrent with EGL_NO_SURFACE.
//
// The display of the first accepted context is kept for the life of the process and later contexts
// are created on it without probing again (EGL does not count eglInitialize calls: terminating it
// would destroy every other context on it; Mesa's libEGL terminates it at exit). A failure is kept
// too: the next context reports it without probing again.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include "gl/platform.hpp"

namespace cardan::gl::detail {
namespace {

// The symbolic name of an eglGetError code.
std::string egl_error_name(EGLint e) {
  switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE: return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP: return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW: return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST: return "EGL_CONTEXT_LOST";
    default: return "EGL error " + std::to_string(e);
  }
}

// "<what> failed (<eglGetError name>)".
std::string failed(const char* what) { return std::string(what) + " failed (" + egl_error_name(eglGetError()) + ")"; }

// Whether the space-separated extension list `list` (may be null) names `ext`.
bool has_extension(const char* list, const char* ext) {
  if (list == nullptr) return false;
  const std::size_t n = std::strlen(ext);
  for (const char* p = list; (p = std::strstr(p, ext)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

// eglGetProcAddress with the loader's signature.
ProcAddress egl_proc(const char* name) { return reinterpret_cast<ProcAddress>(eglGetProcAddress(name)); }

class EglContext final : public Platform {
 public:
  EglContext(EGLDisplay display, EGLContext context, const char* name)
      : display_(display), context_(context), name_(name) {}
  ~EglContext() override {
    eglBindAPI(EGL_OPENGL_API);
    if (eglGetCurrentContext() == context_) eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
  }
  void make_current() override {
    // eglGetCurrentContext answers for the thread's bound API, OpenGL ES unless bound otherwise.
    eglBindAPI(EGL_OPENGL_API);
    if (eglGetCurrentContext() == context_) return;
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) throw GlError(failed("eglMakeCurrent"));
  }
  GetProcAddress loader() const override { return egl_proc; }
  const char* name() const override { return name_; }

 private:
  EGLDisplay display_;
  EGLContext context_;
  const char* name_;
};

// The process-wide EGL state (see the top of this file).
struct Shared {
  std::mutex mutex;
  EGLDisplay display = EGL_NO_DISPLAY;  // of the first accepted context
  const char* name = nullptr;           // its backend name
  std::string failure;                  // why no way worked, once tried
};

Shared& shared() {
  static Shared s;
  return s;
}

// A 4.5 core context on the initialized `display`, current and accepted; throws Unavailable.
std::unique_ptr<EglContext> create_context(EGLDisplay display, const char* name, const Accept& accept) {
  if (!eglBindAPI(EGL_OPENGL_API)) throw Unavailable(failed("eglBindAPI(EGL_OPENGL_API)"));
  const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION,       4,
                            EGL_CONTEXT_MINOR_VERSION,       5,
                            EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                            EGL_NONE};
  const EGLContext context = eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
  if (context == EGL_NO_CONTEXT) throw Unavailable(failed("eglCreateContext of an OpenGL 4.5 core context"));
  auto result = std::make_unique<EglContext>(display, context, name);
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context))
    throw Unavailable(failed("eglMakeCurrent without a surface"));
  if (const std::string why = accept(*result); !why.empty()) throw Unavailable(why);
  return result;
}

// Initializes `display` (from eglGetPlatformDisplayEXT) and makes the first context on it; on any
// failure the display is terminated again and Unavailable thrown.
std::unique_ptr<EglContext> first_context(EGLDisplay display, const char* name, const Accept& accept) {
  if (display == EGL_NO_DISPLAY) throw Unavailable(failed("eglGetPlatformDisplayEXT"));
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) throw Unavailable(failed("eglInitialize"));
  try {
    const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
    for (const char* ext : {"EGL_KHR_create_context", "EGL_KHR_surfaceless_context", "EGL_KHR_no_config_context"})
      if (!has_extension(extensions, ext)) throw Unavailable(std::string("the display lacks ") + ext);
    return create_context(display, name, accept);
  } catch (...) {
    eglTerminate(display);
    throw;
  }
}

// The display of the EGL device with EGL_MESA_device_software; throws Unavailable.
EGLDisplay software_device_display(const char* client, PFNEGLGETPLATFORMDISPLAYEXTPROC get_display) {
  for (const char* ext : {"EGL_EXT_platform_device", "EGL_EXT_device_enumeration", "EGL_EXT_device_query"})
    if (!has_extension(client, ext)) throw Unavailable(std::string("libEGL lacks ") + ext);
  const auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  const auto device_string =
      reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
  if (!query_devices || !device_string) throw Unavailable("libEGL lists device extensions it does not export");
  EGLint count = 0;
  if (!query_devices(0, nullptr, &count)) throw Unavailable(failed("eglQueryDevicesEXT"));
  std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(count));
  if (count > 0 && !query_devices(count, devices.data(), &count)) throw Unavailable(failed("eglQueryDevicesEXT"));
  for (EGLint i = 0; i < count; ++i)
    if (has_extension(device_string(devices[i], EGL_EXTENSIONS), "EGL_MESA_device_software"))
      return get_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
  throw Unavailable("none of the " + std::to_string(count) + " EGL device(s) has EGL_MESA_device_software");
}

// Probes the ways in order (top of the file); keeps the display of the first accepted context.
std::unique_ptr<Platform> probe(Shared& s, const Accept& accept) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  // glvnd's libEGL without a vendor library offers no platforms.
  const char* hint = " (is Mesa's EGL vendor library, libegl-mesa0, installed?)";
  if (client == nullptr)
    throw Unavailable("libEGL lists no client extensions (" + egl_error_name(eglGetError()) + ")" + hint);
  if (!has_extension(client, "EGL_EXT_platform_base"))
    throw Unavailable(std::string("libEGL lacks EGL_EXT_platform_base") + hint);
  const auto get_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_display) throw Unavailable("libEGL does not export eglGetPlatformDisplayEXT");

  std::string why;
  try {
    if (!has_extension(client, "EGL_MESA_platform_surfaceless")) throw Unavailable("libEGL lacks EGL_MESA_platform_surfaceless");
    const EGLDisplay display = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    auto c = first_context(display, "egl-surfaceless", accept);
    s.display = display;
    s.name = "egl-surfaceless";
    return c;
  } catch (const Unavailable& e) {
    why = std::string("surfaceless platform: ") + e.what();
  }
  try {
    const EGLDisplay display = software_device_display(client, get_display);
    auto c = first_context(display, "egl-device", accept);
    s.display = display;
    s.name = "egl-device";
    return c;
  } catch (const Unavailable& e) {
    why += std::string("; device platform: ") + e.what();
  }
  throw Unavailable(why);
}

}  // namespace

std::unique_ptr<Platform> open_egl(const Accept& accept) {
  Shared& s = shared();
  const std::lock_guard lock(s.mutex);
  if (s.display != EGL_NO_DISPLAY) return create_context(s.display, s.name, accept);
  if (!s.failure.empty()) throw Unavailable(s.failure);
  try {
    return probe(s, accept);
  } catch (const Unavailable& e) {
    s.failure = e.what();
    throw;
  }
}

}  // namespace cardan::gl::detail
