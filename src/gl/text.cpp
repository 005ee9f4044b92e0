// Glyph quads: one instance per glyph of 10 floats, the bitmap's top-left corner in pixels, the
// screen vectors along its rows and down its columns (w, 0), (0, h) or, turned for vertical text,
// (0, -w), (h, 0), and its texel rectangle in the atlas (x, y, w, h). The vertex shader maps pixels
// to clip space as x_ndc = 2 x / W - 1, y_ndc = 1 - 2 y / H, so a pixel-aligned quad covers whole
// pixels and the fragment shader fetches one texel per pixel.
#include "gl/text.hpp"

#include <algorithm>
#include <cstdint>

namespace cardan::gl {

namespace {
constexpr int kFloats = 10;   // per glyph instance

// Float attribute `loc` of `size` floats at `offset` floats, per instance.
void instance_attrib(GLuint loc, int size, int offset) {
  EnableVertexAttribArray(loc);
  VertexAttribPointer(loc, size, GL_FLOAT, GL_FALSE, kFloats * static_cast<GLsizei>(sizeof(float)),
                      reinterpret_cast<const void*>(static_cast<std::uintptr_t>(offset) * sizeof(float)));
  VertexAttribDivisor(loc, 1);
}
}  // namespace

GlyphTextures::~GlyphTextures() {
  for (auto& [atlas, t] : textures_) DeleteTextures(1, &t.id);
}

void GlyphTextures::bind(const text::GlyphAtlas& a) {
  Texture& t = textures_[&a];
  if (t.id == 0) GenTextures(1, &t.id);
  BindTexture(GL_TEXTURE_2D, t.id);
  if (t.atlas_id == a.id && t.revision == a.revision && t.width == a.width && t.height == a.height) return;
  PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  TexImage2D(GL_TEXTURE_2D, 0, GL_R8, a.width, a.height, 0, GL_RED, GL_UNSIGNED_BYTE, a.coverage.data());
  TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  t.atlas_id = a.id;
  t.revision = a.revision;
  t.width = a.width;
  t.height = a.height;
}

TextPainter::TextPainter() : program_("plot_text.vert", "plot_text.frag") {
  GenVertexArrays(1, &vao_);
  GenBuffers(1, &vbo_);
  BindVertexArray(vao_);
  BindBuffer(GL_ARRAY_BUFFER, vbo_);
  instance_attrib(0, 2, 0);
  instance_attrib(1, 2, 2);
  instance_attrib(2, 2, 4);
  instance_attrib(3, 4, 6);
  BindVertexArray(0);
  check_error("setting up the text buffers");
}

TextPainter::~TextPainter() {
  DeleteBuffers(1, &vbo_);
  DeleteVertexArrays(1, &vao_);
}

void TextPainter::draw(const text::TextLayout& layout, std::array<int, 2> origin, bool vertical,
                       const std::array<float, 4>& rgba, std::array<float, 2> viewport) {
  if (layout.glyphs.empty()) return;
  std::size_t used = 0;
  for (const text::PlacedGlyph& g : layout.glyphs) {
    std::size_t b = 0;
    while (b < used && batches_[b].atlas != g.atlas) ++b;
    if (b == used) {
      if (used == batches_.size()) batches_.emplace_back();
      batches_[b].atlas = g.atlas;
      batches_[b].floats.clear();
      ++used;
    }
    std::vector<float>& v = batches_[b].floats;
    const float w = static_cast<float>(g.glyph->width), h = static_cast<float>(g.glyph->height);
    float px, py, ex_x, ex_y, ey_x, ey_y;
    if (!vertical) {
      px = static_cast<float>(origin[0] + g.x);
      py = static_cast<float>(origin[1] + g.y);
      ex_x = w, ex_y = 0, ey_x = 0, ey_y = h;
    } else {
      px = static_cast<float>(origin[0] + g.y);
      py = static_cast<float>(origin[1] - g.x);
      ex_x = 0, ex_y = -w, ey_x = h, ey_y = 0;
    }
    v.insert(v.end(), {px, py, ex_x, ex_y, ey_x, ey_y, static_cast<float>(g.glyph->atlas_x),
                       static_cast<float>(g.glyph->atlas_y), w, h});
  }
  program_.use();
  Uniform2f(program_.uniform("u_viewport"), viewport[0], viewport[1]);
  Uniform1i(program_.uniform("u_atlas"), 0);
  Uniform4f(program_.uniform("u_color"), rgba[0], rgba[1], rgba[2], rgba[3]);
  ActiveTexture(GL_TEXTURE0);
  BindVertexArray(vao_);
  BindBuffer(GL_ARRAY_BUFFER, vbo_);
  for (std::size_t b = 0; b < used; ++b) {
    const std::vector<float>& v = batches_[b].floats;
    textures_.bind(*batches_[b].atlas);
    const std::size_t bytes = v.size() * sizeof(float);
    if (bytes > capacity_) {
      capacity_ = std::max(bytes, capacity_ * 2);
      BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(capacity_), nullptr, GL_STREAM_DRAW);
    }
    BufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), v.data());
    DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(v.size() / kFloats));
  }
  BindVertexArray(0);
}

}  // namespace cardan::gl
