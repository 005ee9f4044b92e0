// One off-screen OpenGL 4.5 core context, behind a small RAII type: the only code that knows which
// platform API creates it. Two backends, each compiled in when CMake finds it:
//   egl     EGL without a window system (Mesa's surfaceless platform, else the device platform's
//           software device); OSMesa's successor, the only one on Mesa >= 25.1;
//   osmesa  OSMesa (Mesa < 25.1).
// Nothing draws to the context's own buffer: callers render into framebuffer objects
// (gl/objects.hpp RenderTarget).
//
// Which backend: a Context is asked for auto, egl or osmesa (default: backend_request(), i.e. the
// cardan command line's `--gl`, else the environment variable CARDAN_GL, else auto); auto tries egl,
// then osmesa. A context is kept only when GL_RENDERER is llvmpipe, whatever the backend: images
// are compared byte for byte across machines and backends, which holds only for one rasterizer.
// So on a machine with a GPU, EGL's surfaceless platform (which takes the GPU) is refused and the
// device platform's software device (EGL_MESA_device_software) is used; LIBGL_ALWAYS_SOFTWARE=1
// skips that probe of the GPU. GALLIUM_DRIVER=softpipe makes every backend fail.
//
// All live contexts of a process use one backend: the GL functions (gl/gl.hpp) are loaded from one
// platform's get-proc-address at a time. Contexts of another backend may follow once they are gone.
//
// Usage:
//   cardan::gl::Context ctx;                 // current on this thread, functions loaded
//   std::puts(ctx.info().backend.c_str());   // e.g. "egl-surfaceless"
//   cardan::gl::RenderTarget target(1280, 720, 4);
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cardan::gl {

enum class Backend { automatic, egl, osmesa };

// "auto", "egl", "osmesa".
const char* backend_name(Backend b);

// The backend of `text` ("auto", "egl", "osmesa"); throws GlError "<where>: unknown GL backend ...".
Backend parse_backend(std::string_view text, std::string_view where);

// Sets the process-wide request (the command line's --gl), which wins over CARDAN_GL; nullopt
// clears it again.
void set_backend_request(std::optional<Backend> b);

// The process-wide request: set_backend_request's, else $CARDAN_GL, else auto. Throws GlError when
// CARDAN_GL names no backend.
Backend backend_request();

// The backends compiled in, in the order auto tries them: a subset of {"egl", "osmesa"}.
std::vector<std::string> compiled_backends();

// What the context is, recorded next to images whose bytes depend on it (hash tests).
struct ContextInfo {
  std::string backend;             // "egl-surfaceless", "egl-device" or "osmesa"
  std::string vendor;              // GL_VENDOR
  std::string renderer;            // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string version;             // GL_VERSION
  std::string glsl_version;        // GL_SHADING_LANGUAGE_VERSION
  int max_samples = 0;             // GL_MAX_SAMPLES
  int max_renderbuffer_size = 0;   // GL_MAX_RENDERBUFFER_SIZE, pixels per side
  int max_viewport_width = 0;      // GL_MAX_VIEWPORT_DIMS
  int max_viewport_height = 0;
};

namespace detail {
class Platform;
}

class Context {
 public:
  // Creates a 4.5 core llvmpipe context with `request`'s backend, makes it current on the calling
  // thread and loads the GL functions of gl/gl.hpp. Throws gl::GlError naming every backend tried
  // and why it failed, e.g. "no GL context (asked for auto: egl, then osmesa): egl: surfaceless
  // platform: eglInitialize failed (EGL_NOT_INITIALIZED); ...; osmesa: not compiled in".
  explicit Context(Backend request = backend_request());
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  // Makes the context current on the calling thread (one thread at a time).
  void make_current() const;
  const ContextInfo& info() const { return info_; }

 private:
  std::unique_ptr<detail::Platform> platform_;
  ContextInfo info_;
};

}  // namespace cardan::gl
