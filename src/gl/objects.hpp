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
  // Copies the multisampled colour (every sample) into a spare buffer, and back: a frame's
  // static part (background, floor) is drawn once and restored by a memory copy afterwards.
  void save_color();
  void restore_color() const;
  // Resolves the samples into the single-sample framebuffer.
  void resolve() const;
  // Binds the single-sample framebuffer for drawing over the resolved frame (inset panels, drawn
  // once per pixel), and sets the viewport to the whole frame.
  void bind_resolved() const;
  // Reads the resolved image as RGBA8, bottom row first; out.size() must be width*height*4.
  void read(std::span<std::uint8_t> out) const;

 private:
  int width_, height_, samples_;
  GLuint msaa_fbo_ = 0, resolve_fbo_ = 0;
  GLuint msaa_color_ = 0, msaa_depth_ = 0, resolve_color_ = 0;
  GLuint saved_color_ = 0;   // allocated by the first save_color()
};

}  // namespace cardan::gl
