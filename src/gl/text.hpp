// Text on the GL context, shared by the 2D plots (src/plot/gl_plot.cpp) and the 3D frame's labels
// (src/render/renderer.cpp). The CPU side is src/text: markup, FreeType layout, glyph atlases
// (text::FontCache, text::TextLayout). Here an atlas becomes an R8 texture, uploaded again when
// its revision changes, and a layout is drawn as one quad per glyph mapped texel for texel onto
// the atlas (shaders/plot_text.*): a glyph's pixels are FreeType's coverage at the layout's
// integer position, whatever framebuffer it is drawn into. Needs a current gl::Context.
//
//   gl::TextPainter painter;
//   text::TextLayout l = fonts.layout("t = 12.50 s   \\omega_1", text::FontFace::sans, 26);
//   painter.draw(l, {40, 60}, false, {0.16f, 0.16f, 0.19f, 1}, {1280, 720});   // blending as set
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <vector>

#include "gl/gl.hpp"
#include "gl/objects.hpp"
#include "text/text.hpp"

namespace cardan::gl {

// A glyph atlas's texture, uploaded again when the atlas changed since the last call.
class GlyphTextures {
 public:
  GlyphTextures() = default;
  ~GlyphTextures();
  GlyphTextures(const GlyphTextures&) = delete;
  GlyphTextures& operator=(const GlyphTextures&) = delete;

  // Binds `atlas`'s texture to GL_TEXTURE_2D of the active unit (uploading it first if the atlas
  // is new to this cache, or has grown or gained glyphs since).
  void bind(const text::GlyphAtlas& atlas);

 private:
  struct Texture {
    GLuint id = 0;
    std::uint64_t atlas_id = 0;     // GlyphAtlas::id it holds (a cache may reuse an address)
    std::uint64_t revision = 0;
    int width = 0, height = 0;
  };
  std::map<const text::GlyphAtlas*, Texture> textures_;
};

class TextPainter {
 public:
  // Compiles plot_text.vert/.frag; throws gl::GlError without a current context.
  TextPainter();
  ~TextPainter();
  TextPainter(const TextPainter&) = delete;
  TextPainter& operator=(const TextPainter&) = delete;

  // Draws `layout` with its origin (pen start on the baseline) at pixel `origin` of the current
  // viewport, `viewport` px large, origin top-left and y down. Glyph (gx, gy) of the layout has
  // its bitmap's top-left corner at origin + (gx, gy); vertical text (a y-axis label, read bottom
  // to top) at origin + (gy, -gx). `rgba`: sRGB-encoded colour, straight alpha (times the glyph's
  // coverage). One draw per atlas, in the order the atlases first appear in the layout (not
  // their addresses, which change from run to run: glyphs of two atlases may overlap, and the
  // blending order decides their pixels); blending and the framebuffer are the caller's.
  void draw(const text::TextLayout& layout, std::array<int, 2> origin, bool vertical, const std::array<float, 4>& rgba,
            std::array<float, 2> viewport);

 private:
  Program program_;
  GLuint vao_ = 0, vbo_ = 0;
  std::size_t capacity_ = 0;   // bytes
  GlyphTextures textures_;
  struct Batch {
    const text::GlyphAtlas* atlas = nullptr;
    std::vector<float> floats;
  };
  std::vector<Batch> batches_;   // per draw, storage kept
};

}  // namespace cardan::gl
