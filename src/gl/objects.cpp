// Shader programs and render targets. Colour buffers are plain RGBA8 holding sRGB-encoded
// values: shaders light in linear space and encode on output (shaders/*.frag srgb_encode).
// An GL_RGBA8 target would also average the multisample resolve in linear light, but on
// llvmpipe it costs about a third more CPU per 720p frame (measured: 21 vs 15 ms for the bare
// clear + resolve + read-back), and the difference shows only along edges.
#include "gl/objects.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "gl/shaders.hpp"

namespace cardan::gl {

namespace {
// Compiles one shader stage; throws with the shader's name and the info log.
GLuint compile(GLenum stage, std::string_view name) {
  const std::string_view text = shaders::source(name);
  const GLuint s = CreateShader(stage);
  const GLchar* src = text.data();
  const GLint len = static_cast<GLint>(text.size());
  ShaderSource(s, 1, &src, &len);
  CompileShader(s);
  GLint ok = GL_FALSE;
  GetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint n = 0;
    GetShaderiv(s, GL_INFO_LOG_LENGTH, &n);
    std::string log(static_cast<std::size_t>(n > 1 ? n : 1), '\0');
    GetShaderInfoLog(s, n, nullptr, log.data());
    DeleteShader(s);
    throw GlError("compiling shader " + std::string(name) + " failed:\n" + log.c_str());
  }
  return s;
}

// The name of a framebuffer status code.
const char* status_name(GLenum s) {
  switch (s) {
    case GL_FRAMEBUFFER_UNDEFINED: return "GL_FRAMEBUFFER_UNDEFINED";
    case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT: return "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT";
    case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT: return "GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT";
    case GL_FRAMEBUFFER_UNSUPPORTED: return "GL_FRAMEBUFFER_UNSUPPORTED";
    case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE: return "GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE";
    default: return "incomplete";
  }
}

// Throws when the bound draw framebuffer is not complete.
void check_framebuffer(const char* what) {
  const GLenum s = CheckFramebufferStatus(GL_FRAMEBUFFER);
  if (s != GL_FRAMEBUFFER_COMPLETE) throw GlError(std::string(what) + " framebuffer: " + status_name(s));
}
}  // namespace

Program::Program(std::string_view vertex_name, std::string_view fragment_name) {
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex_name);
  GLuint fs = 0;
  try {
    fs = compile(GL_FRAGMENT_SHADER, fragment_name);
  } catch (...) {
    DeleteShader(vs);
    throw;
  }
  id_ = CreateProgram();
  AttachShader(id_, vs);
  AttachShader(id_, fs);
  LinkProgram(id_);
  DetachShader(id_, vs);
  DetachShader(id_, fs);
  DeleteShader(vs);
  DeleteShader(fs);
  GLint ok = GL_FALSE;
  GetProgramiv(id_, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint n = 0;
    GetProgramiv(id_, GL_INFO_LOG_LENGTH, &n);
    std::string log(static_cast<std::size_t>(n > 1 ? n : 1), '\0');
    GetProgramInfoLog(id_, n, nullptr, log.data());
    DeleteProgram(id_);
    throw GlError("linking shaders " + std::string(vertex_name) + " + " + std::string(fragment_name) +
                  " failed:\n" + log.c_str());
  }
}

Program::~Program() {
  if (id_) DeleteProgram(id_);
}

RenderTarget::RenderTarget(int width, int height, int samples) : width_(width), height_(height), samples_(samples) {
  GLint max_size = 0, max_samples = 0, dims[2] = {0, 0};
  GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  GetIntegerv(GL_MAX_SAMPLES, &max_samples);
  GetIntegerv(GL_MAX_VIEWPORT_DIMS, dims);
  if (width < 1 || height < 1 || width > max_size || height > max_size || width > dims[0] || height > dims[1])
    throw GlError("image size " + std::to_string(width) + "x" + std::to_string(height) +
                  " is outside what this OpenGL can render (1 to " + std::to_string(std::min(max_size, dims[0])) +
                  " pixels per side)");
  if (samples < 1 || samples > max_samples)
    throw GlError("multisampling " + std::to_string(samples) + "x is not available (1 to " +
                  std::to_string(max_samples) + ")");

  GenRenderbuffers(1, &msaa_color_);
  GenRenderbuffers(1, &msaa_depth_);
  GenRenderbuffers(1, &resolve_color_);
  BindRenderbuffer(GL_RENDERBUFFER, msaa_color_);
  RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
  BindRenderbuffer(GL_RENDERBUFFER, msaa_depth_);
  RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
  BindRenderbuffer(GL_RENDERBUFFER, resolve_color_);
  RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  BindRenderbuffer(GL_RENDERBUFFER, 0);
  check_error("allocating the render target");

  GenFramebuffers(1, &msaa_fbo_);
  BindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
  FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_color_);
  FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa_depth_);
  check_framebuffer("multisampled");
  GenFramebuffers(1, &resolve_fbo_);
  BindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
  FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_color_);
  check_framebuffer("resolve");
  BindFramebuffer(GL_FRAMEBUFFER, 0);
}

RenderTarget::~RenderTarget() {
  const GLuint fbos[] = {msaa_fbo_, resolve_fbo_};
  const GLuint rbs[] = {msaa_color_, msaa_depth_, resolve_color_, saved_color_, saved_resolved_};
  DeleteFramebuffers(2, fbos);
  DeleteRenderbuffers(saved_color_ ? 5 : 3, rbs);
}

void RenderTarget::bind() const {
  BindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
  Viewport(0, 0, width_, height_);
}

void RenderTarget::save_background() {
  if (saved_color_ == 0) {
    GenRenderbuffers(1, &saved_color_);
    BindRenderbuffer(GL_RENDERBUFFER, saved_color_);
    RenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_RGBA8, width_, height_);
    GenRenderbuffers(1, &saved_resolved_);
    BindRenderbuffer(GL_RENDERBUFFER, saved_resolved_);
    RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width_, height_);
    BindRenderbuffer(GL_RENDERBUFFER, 0);
    check_error("allocating the saved background");
  }
  CopyImageSubData(msaa_color_, GL_RENDERBUFFER, 0, 0, 0, 0, saved_color_, GL_RENDERBUFFER, 0, 0, 0, 0, width_, height_, 1);
  resolve({0, 0, width_, height_});
  CopyImageSubData(resolve_color_, GL_RENDERBUFFER, 0, 0, 0, 0, saved_resolved_, GL_RENDERBUFFER, 0, 0, 0, 0, width_,
                   height_, 1);
  BindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
}

void RenderTarget::restore_color(const PixelRect& r) const {
  if (saved_color_ == 0) throw GlError("RenderTarget::restore_color before save_background");
  if (r.empty()) return;
  CopyImageSubData(saved_color_, GL_RENDERBUFFER, 0, r.x0, r.y0, 0, msaa_color_, GL_RENDERBUFFER, 0, r.x0, r.y0, 0,
                   r.x1 - r.x0, r.y1 - r.y0, 1);
}

void RenderTarget::restore_resolved() const {
  if (saved_resolved_ == 0) throw GlError("RenderTarget::restore_resolved before save_background");
  CopyImageSubData(saved_resolved_, GL_RENDERBUFFER, 0, 0, 0, 0, resolve_color_, GL_RENDERBUFFER, 0, 0, 0, 0, width_,
                   height_, 1);
}

void RenderTarget::clear_depth(const PixelRect& r) const {
  if (r.empty()) return;
  BindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
  Enable(GL_SCISSOR_TEST);
  Scissor(r.x0, r.y0, r.x1 - r.x0, r.y1 - r.y0);
  DepthMask(GL_TRUE);
  ClearDepth(1.0);
  Clear(GL_DEPTH_BUFFER_BIT);
  Disable(GL_SCISSOR_TEST);
}

// The same source and destination rectangle: a resolve maps each pixel onto itself, so a part
// resolves to the bytes the whole frame's resolve gives there.
void RenderTarget::resolve(const PixelRect& r) const {
  if (r.empty()) return;
  BindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo_);
  BindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
  BlitFramebuffer(r.x0, r.y0, r.x1, r.y1, r.x0, r.y0, r.x1, r.y1, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  BindFramebuffer(GL_FRAMEBUFFER, 0);
}

void RenderTarget::bind_resolved() const {
  BindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
  Viewport(0, 0, width_, height_);
}

void RenderTarget::read(std::span<std::uint8_t> out) const {
  if (out.size() != static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 4)
    throw GlError("RenderTarget::read: buffer size does not match the image");
  BindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
  ReadBuffer(GL_COLOR_ATTACHMENT0);
  PixelStorei(GL_PACK_ALIGNMENT, 1);
  ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, out.data());
  BindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  check_error("reading back the frame");
}

}  // namespace cardan::gl
