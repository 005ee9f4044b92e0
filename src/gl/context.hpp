// One off-screen OpenGL 4.5 core context, behind a small RAII type. This is the only code that
// knows which platform API creates it (OSMesa today; OSMesa is gone from Mesa 25.1, so an EGL
// surfaceless backend can slot in behind the same interface). Nothing draws to the context's
// own buffer: callers render into framebuffer objects (gl/objects.hpp RenderTarget).
//
// Usage:
//   cardan::gl::Context ctx;                 // current on this thread, functions loaded
//   std::puts(ctx.info().renderer.c_str());  // e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
//   cardan::gl::RenderTarget target(1280, 720, 4);
#pragma once

#include <memory>
#include <string>

namespace cardan::gl {

// What the context is, recorded next to images whose bytes depend on it (hash tests).
struct ContextInfo {
  std::string backend;             // "osmesa"
  std::string vendor;              // GL_VENDOR
  std::string renderer;            // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string version;             // GL_VERSION
  std::string glsl_version;        // GL_SHADING_LANGUAGE_VERSION
  int max_samples = 0;             // GL_MAX_SAMPLES
  int max_renderbuffer_size = 0;   // GL_MAX_RENDERBUFFER_SIZE, pixels per side
  int max_viewport_width = 0;      // GL_MAX_VIEWPORT_DIMS
  int max_viewport_height = 0;
};

class Context {
 public:
  // Creates a 4.5 core context, makes it current on the calling thread and loads the GL
  // functions of gl/gl.hpp; throws gl::GlError when any of that fails.
  Context();
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  // Makes the context current on the calling thread (one thread at a time).
  void make_current() const;
  const ContextInfo& info() const { return info_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  ContextInfo info_;
};

}  // namespace cardan::gl
