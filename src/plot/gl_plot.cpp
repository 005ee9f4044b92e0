// DrawList -> GL. Pixel coordinates (origin top-left, y down) go to clip space as
// x_ndc = 2 x / W - 1, y_ndc = 1 - 2 y / H; the read-back (bottom row first) is flipped so the
// image is top row first and pixel (i, j) of the image is the DrawList's [i, i+1) x [j, j+1).
// Colours are sRGB values and are blended as such (as FreeType coverage and print expect; the
// same as Agg/matplotlib), in an RGBA8 framebuffer of this file's own, or (draw_onto) in a
// viewport and scissor rectangle of the caller's framebuffer, W x H being the list's size.
#include "plot/gl_plot.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <cstring>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "gl/context.hpp"
#include "gl/gl.hpp"
#include "gl/objects.hpp"
#include "gl/text.hpp"

namespace cardan::plot {

namespace {

// The figure's framebuffer: one single-sample RGBA8 colour buffer, no depth. (gl::RenderTarget
// is multisampled with depth and a resolve buffer; on llvmpipe allocating those at 3000x2000
// costs 0.8 s of CPU, against 0.09 s for this, and every edge here is antialiased in its shader.)
class PlotTarget {
 public:
  PlotTarget(int width, int height) : width_(width), height_(height) {
    GLint max_size = 0, dims[2] = {0, 0};
    gl::GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    gl::GetIntegerv(GL_MAX_VIEWPORT_DIMS, dims);
    if (width > max_size || height > max_size || width > dims[0] || height > dims[1])
      throw gl::GlError("figure size " + std::to_string(width) + "x" + std::to_string(height) +
                        " is outside what this OpenGL can render (at most " + std::to_string(std::min(max_size, dims[0])) +
                        " pixels per side)");
    gl::GenRenderbuffers(1, &color_);
    gl::BindRenderbuffer(GL_RENDERBUFFER, color_);
    gl::RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    gl::BindRenderbuffer(GL_RENDERBUFFER, 0);
    gl::GenFramebuffers(1, &fbo_);
    gl::BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
    GLenum status = gl::CheckFramebufferStatus(GL_FRAMEBUFFER);
    gl::BindFramebuffer(GL_FRAMEBUFFER, 0);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      release();
      throw gl::GlError("figure framebuffer is incomplete (status " + std::to_string(status) + ")");
    }
    gl::check_error("allocating the figure framebuffer");
  }
  ~PlotTarget() { release(); }
  PlotTarget(const PlotTarget&) = delete;
  PlotTarget& operator=(const PlotTarget&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  void bind() const {
    gl::BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl::Viewport(0, 0, width_, height_);
    gl::Disable(GL_FRAMEBUFFER_SRGB);
  }
  // RGBA8, bottom row first.
  void read(std::span<std::uint8_t> out) const {
    gl::BindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
    gl::ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl::ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, out.data());
    gl::BindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  }

 private:
  void release() {
    if (fbo_) gl::DeleteFramebuffers(1, &fbo_);
    if (color_) gl::DeleteRenderbuffers(1, &color_);
    fbo_ = color_ = 0;
  }
  int width_, height_;
  GLuint fbo_ = 0, color_ = 0;
};

// RAII vertex array + instance buffer, reused across draws.
struct InstanceBuffer {
  GLuint vao = 0, vbo = 0;
  std::size_t capacity = 0;   // bytes

  InstanceBuffer() {
    gl::GenVertexArrays(1, &vao);
    gl::GenBuffers(1, &vbo);
  }
  ~InstanceBuffer() {
    gl::DeleteBuffers(1, &vbo);
    gl::DeleteVertexArrays(1, &vao);
  }
  InstanceBuffer(const InstanceBuffer&) = delete;
  InstanceBuffer& operator=(const InstanceBuffer&) = delete;

  // Uploads `bytes` and binds the VAO.
  void upload(const void* data, std::size_t bytes) {
    gl::BindVertexArray(vao);
    gl::BindBuffer(GL_ARRAY_BUFFER, vbo);
    if (bytes > capacity) {
      capacity = std::max(bytes, capacity * 2);
      gl::BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(capacity), nullptr, GL_STREAM_DRAW);
    }
    gl::BufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), data);
  }
};

// Float attribute `loc` of `size` floats at `offset` floats, per instance, `stride` floats.
void instance_attrib(GLuint loc, int size, int stride, int offset) {
  gl::EnableVertexAttribArray(loc);
  gl::VertexAttribPointer(loc, size, GL_FLOAT, GL_FALSE, stride * static_cast<GLsizei>(sizeof(float)),
                          reinterpret_cast<const void*>(static_cast<std::uintptr_t>(offset) * sizeof(float)));
  gl::VertexAttribDivisor(loc, 1);
}

// Two strokes drawn alike (width, colour, clip; solid): one instanced draw can do both.
bool same_style(const StrokeCmd& a, const StrokeCmd& b) {
  const auto same_rect = [](const std::optional<Rect>& p, const std::optional<Rect>& q) {
    return p.has_value() == q.has_value() &&
           (!p || (p->x0 == q->x0 && p->y0 == q->y0 && p->x1 == q->x1 && p->y1 == q->y1));
  };
  return a.dash.empty() && b.dash.empty() && a.width == b.width && a.color.r == b.color.r && a.color.g == b.color.g &&
         a.color.b == b.color.b && a.color.a == b.color.a && same_rect(a.clip, b.clip);
}

}  // namespace

struct GlPlotter::Impl {
  gl::Program line{"plot_line.vert", "plot_line.frag"};
  gl::Program point{"plot_point.vert", "plot_point.frag"};
  gl::Program fill{"plot_fill.vert", "plot_fill.frag"};
  gl::Program layer{"plot_layer.vert", "plot_layer.frag"};
  gl::Program image{"plot_image.vert", "plot_image.frag"};
  GLuint image_texture = 0;
  gl::TextPainter text;
  InstanceBuffer lines, points;
  GLuint empty_vao = 0;
  std::vector<float> scratch;
  std::unique_ptr<PlotTarget> target;   // kept while figures keep their size
  float viewport[2] = {0, 0};
  // The shaders clip on gl_FragCoord, which counts from the framebuffer's corner, not the
  // viewport's: a list drawn at an offset (draw_onto) shifts its clip rectangles with it.
  float clip_shift[2] = {0, 0};

  Impl() {
    gl::GenVertexArrays(1, &empty_vao);
    lines.upload(nullptr, 0);
    instance_attrib(0, 4, 5, 0);
    instance_attrib(1, 1, 5, 4);
    points.upload(nullptr, 0);
    gl::EnableVertexAttribArray(0);
    gl::VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
    gl::check_error("setting up the plot buffers");
  }
  ~Impl() {
    if (image_texture) gl::DeleteTextures(1, &image_texture);
    gl::DeleteVertexArrays(1, &empty_vao);
  }

  static void set_color(const gl::Program& p, const Color& c) {
    gl::Uniform4f(p.uniform("u_color"), c.r, c.g, c.b, c.a);
  }


  void set_clip(const gl::Program& p, const std::optional<Rect>& clip) {
    Rect r = clip.value_or(Rect{-1e9f, -1e9f, 1e9f, 1e9f});
    gl::Uniform4f(p.uniform("u_clip"), r.x0 + clip_shift[0], r.y0 + clip_shift[1], r.x1 + clip_shift[0],
                  r.y1 + clip_shift[1]);
  }

  void draw_fill(const FillCmd& f) {
    fill.use();
    gl::Uniform2f(fill.uniform("u_viewport"), viewport[0], viewport[1]);
    gl::Uniform4f(fill.uniform("u_rect"), f.rect.x0, f.rect.y0, f.rect.x1, f.rect.y1);
    set_color(fill, f.color);
    gl::BindVertexArray(empty_vao);
    gl::DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  }

  void draw_image(const ImageCmd& m) {
    if (m.width <= 0 || m.height <= 0) return;
    if (!image_texture) gl::GenTextures(1, &image_texture);
    gl::ActiveTexture(GL_TEXTURE0);
    gl::BindTexture(GL_TEXTURE_2D, image_texture);
    gl::PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl::TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, m.width, m.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, m.rgba.data());
    gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    image.use();
    gl::Uniform2f(image.uniform("u_viewport"), viewport[0], viewport[1]);
    gl::Uniform4f(image.uniform("u_rect"), static_cast<float>(m.x), static_cast<float>(m.y),
                  static_cast<float>(m.x + m.shown_width()), static_cast<float>(m.y + m.shown_height()));
    gl::Uniform1i(image.uniform("u_image"), 0);
    gl::BindVertexArray(empty_vao);
    gl::DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  }

  void draw_stroke(const StrokeCmd& s) {
    scratch.clear();
    double dist = 0;
    for (std::size_t k = 2; k + 1 < s.xy.size(); k += 2) {
      float x0 = s.xy[k - 2], y0 = s.xy[k - 1], x1 = s.xy[k], y1 = s.xy[k + 1];
      if (std::isnan(x0) || std::isnan(x1)) continue;
      scratch.insert(scratch.end(), {x0, y0, x1, y1, static_cast<float>(dist)});
      dist += std::hypot(double(x1) - x0, double(y1) - y0);
    }
    if (scratch.empty()) {
      // A lone point of a line is drawn as a dot of the line's width.
      return;
    }
    float width = std::max(1.0f, s.width);
    Color c = s.color;
    if (s.width < 1.0f) c.a *= s.width;
    line.use();
    gl::Uniform2f(line.uniform("u_viewport"), viewport[0], viewport[1]);
    gl::Uniform1f(line.uniform("u_half"), 0.5f * width + 1.0f);
    gl::Uniform1f(line.uniform("u_width"), width);
    set_color(line, c);
    set_clip(line, s.clip);
    float dash[4] = {0, 0, 0, 0};
    float total = 0;
    if (!s.dash.empty()) {
      for (std::size_t k = 0; k < 4; ++k) dash[k] = s.dash[k % s.dash.size()];
      if (s.dash.size() % 2 == 1) {   // odd patterns repeat to even length, as in SVG
        dash[2] = s.dash[0];
        dash[3] = s.dash.size() > 1 ? s.dash[1] : s.dash[0];
      }
      total = dash[0] + dash[1] + dash[2] + dash[3];
    }
    gl::Uniform4f(line.uniform("u_dash"), dash[0], dash[1], dash[2], dash[3]);
    gl::Uniform1f(line.uniform("u_dash_total"), total);
    lines.upload(scratch.data(), scratch.size() * sizeof(float));
    gl::DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(scratch.size() / 5));
  }

  void draw_markers(const MarkersCmd& m) {
    if (m.xy.size() < 2) return;
    float d = std::max(1.0f, m.diameter);
    Color c = m.color;
    if (m.diameter < 1.0f) c.a *= m.diameter * m.diameter;
    point.use();
    gl::Uniform2f(point.uniform("u_viewport"), viewport[0], viewport[1]);
    gl::Uniform1f(point.uniform("u_half"), 0.5f * d + 1.0f);
    gl::Uniform1f(point.uniform("u_diameter"), d);
    set_color(point, c);
    set_clip(point, m.clip);
    points.upload(m.xy.data(), m.xy.size() * sizeof(float));
    gl::DrawArrays(GL_POINTS, 0, static_cast<GLsizei>(m.xy.size() / 2));
  }

  void draw_text(const TextCmd& t) {
    text.draw(t.layout, {t.x, t.y}, t.vertical, {t.color.r, t.color.g, t.color.b, t.color.a}, {viewport[0], viewport[1]});
  }

  void draw_command(const DrawCmd& c) {
    if (auto* f = std::get_if<FillCmd>(&c)) draw_fill(*f);
    else if (auto* s = std::get_if<StrokeCmd>(&c)) draw_stroke(*s);
    else if (auto* p = std::get_if<MarkersCmd>(&c)) draw_markers(*p);
    else if (auto* t = std::get_if<TextCmd>(&c)) draw_text(*t);
    else if (auto* i = std::get_if<ImageCmd>(&c)) draw_image(*i);
  }

  // The blending every list is drawn with: colours over what is there by their alpha; alpha
  // composited as premultiplied (an opaque framebuffer stays opaque).
  static void set_state() {
    gl::Disable(GL_DEPTH_TEST);
    gl::Disable(GL_CULL_FACE);
    gl::Enable(GL_PROGRAM_POINT_SIZE);
    gl::Enable(GL_BLEND);
    gl::BlendEquation(GL_FUNC_ADD);
    gl::BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  }
};

GlPlotter::GlPlotter() : impl_(std::make_unique<Impl>()) {}
GlPlotter::~GlPlotter() = default;

image::Rgba8 GlPlotter::draw(const DrawList& list) {
  Impl& m = *impl_;
  auto tp = std::chrono::steady_clock::now();
  std::clock_t cp = std::clock();
  static const bool prof = std::getenv("CARDAN_PLOT_PROFILE") != nullptr;
  auto lap = [&](const char* what) {
    if (!prof) return;
    gl::Finish();
    auto now = std::chrono::steady_clock::now();
    std::clock_t c = std::clock();
    std::fprintf(stderr, "  %s %.3f s wall %.3f s cpu\n", what, std::chrono::duration<double>(now - tp).count(),
                 double(c - cp) / CLOCKS_PER_SEC);
    tp = now;
    cp = c;
  };
  lap("start");
  if (!m.target || m.target->width() != list.width || m.target->height() != list.height) {
    m.target.reset();
    m.target = std::make_unique<PlotTarget>(list.width, list.height);
  }
  PlotTarget& target = *m.target;
  lap("target");
  target.bind();
  m.viewport[0] = static_cast<float>(list.width);
  m.viewport[1] = static_cast<float>(list.height);
  Impl::set_state();
  const Color& bg = list.background;
  gl::ClearColor(bg.r, bg.g, bg.b, bg.a);
  gl::Clear(GL_COLOR_BUFFER_BIT);
  lap("clear");
  for (const DrawCmd& c : list.commands) {
    m.draw_command(c);
    if (prof && std::holds_alternative<MarkersCmd>(c)) lap("markers");
  }
  lap("rest");
  gl::check_error("drawing the figure");
  image::Rgba8 out;
  out.width = list.width;
  out.height = list.height;
  std::vector<std::uint8_t> bottom_up(static_cast<std::size_t>(list.width) * list.height * 4);
  target.read(bottom_up);
  gl::check_error("reading the figure back");
  lap("read");
  out.pixels.resize(bottom_up.size());
  const std::size_t row = static_cast<std::size_t>(list.width) * 4;
  for (int y = 0; y < list.height; ++y)
    std::memcpy(&out.pixels[static_cast<std::size_t>(y) * row],
                &bottom_up[static_cast<std::size_t>(list.height - 1 - y) * row], row);
  return out;
}

void GlPlotter::draw_onto(const DrawList& list, int x0, int y0, int frame_height) {
  Impl& m = *impl_;
  // The list's rectangle in GL's window coordinates (rows bottom up); the scissor keeps every
  // fragment in it (points and line caps reach past the viewport).
  const int gl_y = frame_height - y0 - list.height;
  gl::Viewport(x0, gl_y, list.width, list.height);
  gl::Enable(GL_SCISSOR_TEST);
  gl::Scissor(x0, gl_y, list.width, list.height);
  m.viewport[0] = static_cast<float>(list.width);
  m.viewport[1] = static_cast<float>(list.height);
  m.clip_shift[0] = static_cast<float>(x0);
  m.clip_shift[1] = static_cast<float>(-gl_y);
  Impl::set_state();
  if (list.background.a > 0)
    m.draw_fill(FillCmd{{0, 0, static_cast<float>(list.width), static_cast<float>(list.height)}, list.background});
  for (const DrawCmd& c : list.commands) m.draw_command(c);
  m.clip_shift[0] = m.clip_shift[1] = 0;
  gl::Disable(GL_SCISSOR_TEST);
  gl::Disable(GL_PROGRAM_POINT_SIZE);
  gl::Disable(GL_BLEND);
  gl::BindVertexArray(0);
  gl::check_error("drawing onto the frame");
}

PlotLayer::PlotLayer(int width, int height) : width_(width), height_(height) {
  gl::GenTextures(1, &texture_);
  gl::BindTexture(GL_TEXTURE_2D, texture_);
  gl::TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl::BindTexture(GL_TEXTURE_2D, 0);
  GLint bound = 0;
  gl::GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &bound);
  gl::GenFramebuffers(1, &fbo_);
  gl::BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  gl::FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);
  const GLenum status = gl::CheckFramebufferStatus(GL_FRAMEBUFFER);
  gl::BindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(bound));
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    gl::DeleteFramebuffers(1, &fbo_);
    gl::DeleteTextures(1, &texture_);
    throw gl::GlError("plot layer framebuffer is incomplete (status " + std::to_string(status) + ")");
  }
  clear();
  gl::check_error("allocating a plot layer");
}

PlotLayer::~PlotLayer() {
  gl::DeleteFramebuffers(1, &fbo_);
  gl::DeleteTextures(1, &texture_);
}

void PlotLayer::clear() {
  GLint bound = 0;
  gl::GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &bound);
  gl::BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  gl::ClearColor(0, 0, 0, 0);
  gl::Clear(GL_COLOR_BUFFER_BIT);
  gl::BindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(bound));
}

void GlPlotter::draw_into(PlotLayer& layer, const DrawList& list) {
  Impl& m = *impl_;
  GLint bound = 0;
  gl::GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &bound);
  gl::BindFramebuffer(GL_FRAMEBUFFER, layer.fbo_);
  gl::Viewport(0, 0, layer.width_, layer.height_);
  gl::Disable(GL_SCISSOR_TEST);
  m.viewport[0] = static_cast<float>(list.width);
  m.viewport[1] = static_cast<float>(list.height);
  Impl::set_state();
  if (list.background.a > 0)
    m.draw_fill(FillCmd{{0, 0, static_cast<float>(list.width), static_cast<float>(list.height)}, list.background});
  for (const DrawCmd& c : list.commands) m.draw_command(c);
  gl::Disable(GL_PROGRAM_POINT_SIZE);
  gl::Disable(GL_BLEND);
  gl::BindVertexArray(0);
  gl::BindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(bound));
  gl::check_error("drawing into a plot layer");
}

void GlPlotter::draw_layer_onto(const PlotLayer& layer, int x0, int y0, int frame_height) {
  Impl& m = *impl_;
  const int gl_y = frame_height - y0 - layer.height_;
  gl::Viewport(x0, gl_y, layer.width_, layer.height_);
  gl::Enable(GL_SCISSOR_TEST);
  gl::Scissor(x0, gl_y, layer.width_, layer.height_);
  gl::Enable(GL_BLEND);
  gl::BlendEquation(GL_FUNC_ADD);
  gl::BlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  m.layer.use();
  gl::Uniform1i(m.layer.uniform("u_layer"), 0);
  gl::Uniform2f(m.layer.uniform("u_origin"), static_cast<float>(x0), static_cast<float>(gl_y));
  gl::ActiveTexture(GL_TEXTURE0);
  gl::BindTexture(GL_TEXTURE_2D, layer.texture_);
  gl::BindVertexArray(m.empty_vao);
  gl::DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  gl::BindVertexArray(0);
  gl::BindTexture(GL_TEXTURE_2D, 0);
  gl::Disable(GL_SCISSOR_TEST);
  gl::Disable(GL_BLEND);
  gl::check_error("compositing a plot layer");
}

DrawList batch_draws(DrawList in) {
  DrawList out;
  out.width = in.width;
  out.height = in.height;
  out.background = in.background;
  std::vector<TextCmd> texts;
  for (DrawCmd& c : in.commands) {
    if (auto* t = std::get_if<TextCmd>(&c)) {
      auto into = std::find_if(texts.begin(), texts.end(), [&](const TextCmd& u) {
        return u.vertical == t->vertical && u.color.r == t->color.r && u.color.g == t->color.g &&
               u.color.b == t->color.b && u.color.a == t->color.a;
      });
      if (into == texts.end()) {
        texts.push_back(std::move(*t));
        continue;
      }
      // Re-anchor the glyphs on the first text's origin (vertical: glyph (gx, gy) sits at
      // (x + gy, y - gx)).
      const int dx = t->x - into->x, dy = t->y - into->y;
      for (PlacedGlyph g : t->layout.glyphs) {
        g.x += t->vertical ? -dy : dx;
        g.y += t->vertical ? dx : dy;
        into->layout.glyphs.push_back(g);
      }
      continue;
    }
    if (auto* s = std::get_if<StrokeCmd>(&c); s && !out.commands.empty())
      if (auto* last = std::get_if<StrokeCmd>(&out.commands.back()); last && same_style(*last, *s)) {
        const float nan = std::numeric_limits<float>::quiet_NaN();
        last->xy.insert(last->xy.end(), {nan, nan});
        last->xy.insert(last->xy.end(), s->xy.begin(), s->xy.end());
        continue;
      }
    out.commands.push_back(std::move(c));
  }
  for (TextCmd& t : texts) out.commands.emplace_back(std::move(t));
  return out;
}

image::Rgba8 render_figure(const Figure& figure, FigureLayout& layout, FontCache& fonts, gl::Context* context) {
  std::optional<gl::Context> own;
  if (context) {
    context->make_current();
  } else {
    own.emplace();
  }
  layout = layout_figure(figure, fonts);
  GlPlotter plotter;
  return plotter.draw(layout.draw);
}

image::Rgba8 render_figure(const Figure& figure, gl::Context* context) {
  FontCache fonts;
  FigureLayout layout;
  return render_figure(figure, layout, fonts, context);
}

}  // namespace cardan::plot
