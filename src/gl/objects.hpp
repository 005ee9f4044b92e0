// Small RAII helpers over the GL functions of gl/gl.hpp, shared by the 3D renderer and the
// 2D plots: a linked shader program built from embedded shader files, and a render target
// (a multisampled framebuffer resolved into a single-sample one that is read back).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "gl/gl.hpp"

namespace cardan::gl {

// A rectangle of pixels in GL's window coordinates (x right, y up from the bottom row):
// [x0, x1) x [y0, y1); empty when x0 >= x1 or y0 >= y1.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x0 >= x1 || y0 >= y1; }
};

class Program {
 public:
  // Compiles and links the embedded shaders `vertex_name` and `fragment_name` (names as in
  // gl/shaders.hpp); throws GlError with the shader's name and info log on failure.
  Program(std::string_view vertex_name, std::string_view fragment_name);
  ~Program();
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;

  GLuint id() const { return id_; }
  void use() const { UseProgram(id_); }
  // The location of a uniform; -1 (ignored by glUniform*) when the linker removed it.
  GLint uniform(const char* name) const { return GetUniformLocation(id_, name); }

 private:
  GLuint id_ = 0;
};

// Where frames are drawn: colour (RGBA8; cardan's shaders write sRGB-encoded values) and 24-bit depth with `samples` samples
// per pixel, resolved into a single-sample RGBA8 framebuffer for read-back. Sizes are checked
// against the context's limits before anything is allocated.
class RenderTarget {
 public:
  RenderTarget(int width, int height, int samples);
  ~RenderTarget();
  RenderTarget(const RenderTarget&) = delete;
  RenderTarget& operator=(const RenderTarget&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  int samples() const { return samples_; }
  // Binds the multisampled framebuffer for drawing and sets the viewport.
  void bind() const;
  // The frame's static part (background, floor), drawn once into the multisampled buffer: keeps
  // a copy of its samples and of its resolved pixels (resolving the whole frame).
  void save_background();
  // Copies the saved samples back into `r` of the multisampled buffer (a memory copy), and the
  // saved resolved pixels over the whole single-sample buffer.
  void restore_color(const PixelRect& r) const;
  void restore_resolved() const;
  // Clears the depth of the samples in `r` to 1.
  void clear_depth(const PixelRect& r) const;
  // Resolves the samples of `r` into the single-sample framebuffer (each pixel as a resolve of
  // the whole frame gives it).
  void resolve(const PixelRect& r) const;
  // Binds the single-sample framebuffer for drawing over the resolved frame (inset panels, drawn
  // once per pixel), and sets the viewport to the whole frame.
  void bind_resolved() const;
  // Reads the resolved image as RGBA8, bottom row first; out.size() must be width*height*4.
  void read(std::span<std::uint8_t> out) const;

 private:
  int width_, height_, samples_;
  GLuint msaa_fbo_ = 0, resolve_fbo_ = 0;
  GLuint msaa_color_ = 0, msaa_depth_ = 0, resolve_color_ = 0;
  GLuint saved_color_ = 0, saved_resolved_ = 0;   // allocated by the first save_background()
};

}  // namespace cardan::gl
