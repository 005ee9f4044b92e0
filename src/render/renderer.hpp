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
  // Draws every frame whole (clear, depth and resolve over the whole frame) instead of the
  // rectangle its moving parts can cover; the same bytes, slower (tests compare the two).
  void set_full_frames(bool whole) { full_frames_ = whole; }
  // Where the last frame drew over the saved background (GL window pixels): the chain with its
  // trails first (the only rectangle with depth), its shadows on the floor, then each label.
  std::span<const gl::PixelRect> drawn() const { return drawn_; }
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
  struct PlacedLabel {
    text::TextLayout layout;
    int x = 0, y = 0;                  // pen start, px from the top-left corner
    Color color;                       // sRGB-encoded
  };
  void pack_instances(const DrawList& list);
  void pack_casters(const DrawList& list);
  void pack_lines(const DrawList& list);
  void layout_labels(const DrawList& list);
  // Sets drawn_ to the pixels this frame's meshes, trails and points can touch (packed above;
  // the first rectangle, the only one with depth), then its shadows, then each label.
  void dynamic_rects(const Camera& camera, const Floor& floor, bool shadows);
  void draw_labels();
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
  double line_pad_px_ = 0;               // half the widest trail or point
  std::vector<PlacedLabel> labels_;
  std::vector<gl::PixelRect> drawn_;     // where the last frame drew over the saved background
  bool full_frames_ = false;
};

}  // namespace cardan::render
