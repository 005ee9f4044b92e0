// The GL backend: draws a DrawList into a multisampled render target and reads it back.
// The only code of cardan_render that calls OpenGL. Needs a current gl::Context.
//
//   gl::Context ctx;
//   render::Renderer r(1280, 720, 4);
//   r.draw(list, camera);             // draw + resolve
//   r.read(pixels);                   // RGBA8, bottom row first (PngOptions::bottom_up)
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "gl/objects.hpp"
#include "gl/text.hpp"
#include "render/camera.hpp"
#include "render/draw_list.hpp"
#include "text/text.hpp"

namespace cardan::render {

class Renderer {
 public:
  Renderer(int width, int height, int samples = 4);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  int width() const { return target_.width(); }
  int height() const { return target_.height(); }
  // Draws `list` seen by `camera` and resolves the samples (GL work may still be running).
  void draw(const DrawList& list, const Camera& camera);
  // Binds the resolved frame for drawing over it (after draw, before read), viewport the frame.
  void bind_resolved() const { target_.bind_resolved(); }
  // Waits until the GL has finished drawing (to time drawing apart from read-back).
  void finish() const;
  // The last frame as RGBA8, bottom row first; out.size() == width * height * 4.
  void read(std::span<std::uint8_t> out) const;

 private:
  struct Mesh {
    GLuint vao = 0, vbo = 0, ibo = 0;
    GLsizei count = 0;
  };
  void make_mesh(Mesh& mesh, const std::vector<float>& vertices, const std::vector<std::uint32_t>& indices);
  void pack_instances(const DrawList& list);
  void draw_labels(const DrawList& list);
  void draw_shadows(const DrawList& list, const float* view_proj);

  gl::RenderTarget target_;
  gl::Program mesh_program_, floor_program_, line_program_, shadow_program_;
  gl::TextPainter text_;               // labels, from the figures' text engine
  text::FontCache fonts_;
  Mesh cylinder_, sphere_;
  GLuint instance_vbo_ = 0;
  std::size_t instance_capacity_ = 0;    // floats
  GLuint floor_vao_ = 0, floor_vbo_ = 0;
  GLuint shadow_vao_ = 0, shadow_vbo_ = 0;
  std::size_t shadow_capacity_ = 0;      // floats
  GLuint line_vao_ = 0, line_vbo_ = 0;
  std::size_t line_capacity_ = 0;        // floats
  // Scratch reused frame to frame (no allocation once warm).
  std::vector<float> instances_;         // cylinders, then spheres
  std::size_t cylinder_instances_ = 0, sphere_instances_ = 0;
  std::vector<float> static_key_;        // camera and floor of the saved background
  std::vector<float> casters_;           // shadow casters: a.xyz, radius, b.xyz
  std::vector<float> line_vertices_;
};

}  // namespace cardan::render
