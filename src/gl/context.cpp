// gl::Context (context.hpp): the request becomes a list of backends (auto: egl, then osmesa; while
// contexts live, only theirs), each is asked in turn for a context (platform.hpp), and the first
// whose renderer is llvmpipe is kept. The reasons of the others make up the error when none is.
#include "gl/context.hpp"

#include <malloc.h>

#include <atomic>
#include <cstdlib>
#include <mutex>

#include "gl/gl.hpp"
#include "gl/platform.hpp"

namespace cardan::gl {
namespace {

// set_backend_request's value, -1 while unset.
std::atomic<int> explicit_request{-1};

// The live contexts of the process: all of one backend.
struct Live {
  std::mutex mutex;
  int count = 0;
  Backend backend = Backend::automatic;
};

Live& live() {
  static Live l;
  return l;
}

// GL string query that tolerates a null answer.
std::string gl_string(GLenum name) {
  const GLubyte* s = GetString(name);
  return s ? reinterpret_cast<const char*>(s) : "";
}

// The strings and limits of the current context.
ContextInfo query_info(const char* backend) {
  ContextInfo info;
  info.backend = backend;
  info.vendor = gl_string(GL_VENDOR);
  info.renderer = gl_string(GL_RENDERER);
  info.version = gl_string(GL_VERSION);
  info.glsl_version = gl_string(GL_SHADING_LANGUAGE_VERSION);
  GetIntegerv(GL_MAX_SAMPLES, &info.max_samples);
  GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &info.max_renderbuffer_size);
  GLint dims[2] = {0, 0};
  GetIntegerv(GL_MAX_VIEWPORT_DIMS, dims);
  info.max_viewport_width = dims[0];
  info.max_viewport_height = dims[1];
  return info;
}

// llvmpipe bins each scene into 64 KiB blocks and frees them once the scene is rasterised, and
// every draw with new uniforms copies its whole fragment state (tens of KiB) into them. glibc
// hands the top of the heap back to the kernel whenever 128 KiB of it are free, so each frame
// faulted the same memory in again, zeroed: on the 720p animation with four inset panels
// (scenes/double_overlay.toml) 14 ms of CPU a frame (the GL work 44 against 30 ms), most of
// the panels' cost. Up to 256 MiB free at the top of the heap are kept instead.
void keep_heap() {
  static std::once_flag once;
  std::call_once(once, [] { mallopt(M_TRIM_THRESHOLD, 256 << 20); });
}

// A context of backend `b`, accepted by `accept`; throws detail::Unavailable.
std::unique_ptr<detail::Platform> open(Backend b, const detail::Accept& accept) {
  switch (b) {
    case Backend::egl:
#if CARDAN_GL_EGL
      return detail::open_egl(accept);
#else
      throw detail::Unavailable("not compiled in");
#endif
    case Backend::osmesa:
#if CARDAN_GL_OSMESA
      return detail::open_osmesa(accept);
#else
      throw detail::Unavailable("not compiled in");
#endif
    case Backend::automatic: break;
  }
  throw detail::Unavailable("not a backend");
}

}  // namespace

const char* backend_name(Backend b) {
  switch (b) {
    case Backend::automatic: return "auto";
    case Backend::egl: return "egl";
    case Backend::osmesa: return "osmesa";
  }
  return "?";
}

Backend parse_backend(std::string_view text, std::string_view where) {
  for (Backend b : {Backend::automatic, Backend::egl, Backend::osmesa})
    if (text == backend_name(b)) return b;
  throw GlError(std::string(where) + ": unknown GL backend \"" + std::string(text) + "\" (expected auto, egl or osmesa)");
}

void set_backend_request(std::optional<Backend> b) { explicit_request.store(b ? static_cast<int>(*b) : -1); }

Backend backend_request() {
  if (const int r = explicit_request.load(); r >= 0) return static_cast<Backend>(r);
  const char* env = std::getenv("CARDAN_GL");
  if (env == nullptr || *env == '\0') return Backend::automatic;
  return parse_backend(env, "CARDAN_GL");
}

std::vector<std::string> compiled_backends() {
  std::vector<std::string> out;
  if (CARDAN_GL_EGL) out.emplace_back("egl");
  if (CARDAN_GL_OSMESA) out.emplace_back("osmesa");
  return out;
}

Context::Context(Backend request) {
  Live& l = live();
  const std::lock_guard lock(l.mutex);
  std::vector<Backend> order;
  if (request == Backend::automatic) order = {Backend::egl, Backend::osmesa};
  else order = {request};
  if (l.count > 0) {
    if (request == Backend::automatic) order = {l.backend};
    else if (request != l.backend)
      throw GlError(std::string("no ") + backend_name(request) + " GL context while " + std::to_string(l.count) + " " +
                    backend_name(l.backend) + " context(s) live in this process (one backend at a time)");
  }
  // With contexts live, their functions are loaded already (and in use on other threads).
  const bool load = l.count == 0;
  const detail::Accept accept = [&](detail::Platform& p) -> std::string {
    if (load) {
      try {
        load_functions(p.loader());
      } catch (const GlError& e) {
        return e.what();
      }
    }
    info_ = query_info(p.name());
    if (info_.renderer.rfind("llvmpipe", 0) != 0) return "the renderer is \"" + info_.renderer + "\", not llvmpipe";
    return "";
  };
  std::string why;
  Backend chosen = Backend::automatic;
  for (Backend b : order) {
    try {
      platform_ = open(b, accept);
      chosen = b;
      break;
    } catch (const detail::Unavailable& e) {
      why += std::string(why.empty() ? "" : "; ") + backend_name(b) + ": " + e.what();
    }
  }
  if (!platform_) {
    const std::string asked = request == Backend::automatic && order.size() > 1 ? "auto: egl, then osmesa"
                                                                                : backend_name(order.front());
    throw GlError("no GL context (asked for " + asked + "): " + why);
  }
  check_error("querying the new OpenGL context");
  ++l.count;
  l.backend = chosen;
  keep_heap();
}

Context::~Context() {
  platform_.reset();
  Live& l = live();
  const std::lock_guard lock(l.mutex);
  --l.count;
}

void Context::make_current() const { platform_->make_current(); }

}  // namespace cardan::gl
