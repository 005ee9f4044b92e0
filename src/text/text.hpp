// Text for figures: UTF-8 decoding, a small label markup, FreeType glyphs rasterised at the
// exact pixel size asked (never scaled bitmaps), kerning, measuring, and a CPU glyph atlas per
// (face, pixel size) that the GL backend uploads as a texture. No GL here.
//
// Label markup (parse_markup):
//   - Text is UTF-8; any character DejaVu has is drawn as is (Greek letters may be typed: φ, θ).
//   - `\name` is a Greek letter or symbol: \alpha .. \omega, \Gamma .. \Omega (capitals), and
//     \pm \times \cdot \deg \infty \minus \approx \le \ge \partial. Unknown names are an error.
//   - A bare Greek name that is a whole word (not inside a longer run of letters) is the letter
//     too: "phi_1" == "\phi_1", "omega = 0.5"; "alphabet" and "Phil" stay as typed.
//   - `_` starts a subscript, `^` a superscript: either a `{...}` group (which may nest) or the
//     longest run of ASCII letters and digits that follows: "theta_2", "x_{max}", "10^{-3}", "t_end".
//   - `\\`, `\_`, `\^`, `\{`, `\}` are the literal characters.
//   - '-' followed by a digit or '.' at the start or after a space, '(' or '=' is drawn as the minus
//     sign U+2212, so "-0.5" reads as a number.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace cardan::text {

class TextError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Decodes UTF-8 into code points; throws TextError on malformed input (naming the byte offset).
std::u32string decode_utf8(std::string_view text);

// Encodes code points as UTF-8.
std::string encode_utf8(std::u32string_view text);

// One piece of a parsed label: code points at one script level.
struct TextRun {
  std::u32string text;
  // Script nesting path from the baseline, e.g. {-1} for a subscript, {+1, -1} for a subscript of
  // a superscript. Its size is the depth; it decides the size and shift of the run.
  std::vector<int> path;
};

// Parses the markup above into runs; throws TextError for an unknown \name or an unclosed group.
std::vector<TextRun> parse_markup(std::string_view label);

// The markup for a state column name: "phi1" -> "\phi_1", "dtheta2" -> "d\theta_2/dt", "t" -> "t".
std::string column_label(std::string_view column);

// The unit of a state column: "rad" for angles, "rad/s" for rates, "s" for t, "" otherwise.
std::string column_unit(std::string_view column);

enum class FontFace { sans, sans_bold, serif, mono };

// The DejaVu file for a face (under /usr/share/fonts/truetype/dejavu unless CARDAN_FONT_DIR is set).
std::filesystem::path font_file(FontFace face);

// One rasterised glyph in an atlas.
struct Glyph {
  int atlas_x = 0, atlas_y = 0;   // top-left of the bitmap in the atlas, px
  int width = 0, height = 0;      // bitmap size, px
  int bearing_x = 0, bearing_y = 0;   // pen -> bitmap left, baseline -> bitmap top (up), px
  double advance = 0;             // pen advance, px
  unsigned index = 0;             // FreeType glyph index (for kerning, and vector output)
  char32_t code = 0;              // the character it draws
};

// A single-channel coverage atlas of the glyphs of one face at one pixel size, filled on demand.
struct GlyphAtlas {
  std::uint64_t id = 0;                   // unique in the process (GL textures key on it, not the address)
  FontFace face = FontFace::sans;         // its glyphs come from font_file(face)
  int pixel_size = 0;
  int width = 0, height = 0;              // atlas size, px
  std::vector<std::uint8_t> coverage;     // width * height, top row first
  std::map<char32_t, Glyph> glyphs;
  int shelf_x = 0, shelf_y = 0, shelf_h = 0;   // packing cursor
  std::uint64_t revision = 0;             // bumped whenever coverage changes
  double ascender = 0, descender = 0, line_height = 0;   // px (descender < 0)
};

// A positioned glyph of laid-out text, relative to the text origin (pen start on the baseline),
// x right, y down.
struct PlacedGlyph {
  const GlyphAtlas* atlas = nullptr;
  const Glyph* glyph = nullptr;
  int x = 0, y = 0;                 // top-left of the bitmap, px (integer: crisp)
};

struct TextLayout {
  std::vector<PlacedGlyph> glyphs;
  double advance = 0;               // total width along the baseline, px
  double ascent = 0;                // above the baseline (incl. superscripts), px, > 0
  double descent = 0;               // below the baseline (incl. subscripts), px, > 0
  int ink_left = 0, ink_top = 0, ink_right = 0, ink_bottom = 0;   // bitmap bounds, px
};

// Glyph sizes for script levels: size(d) = round(size * 0.7^d) for nesting depth d, min 4 px.
int script_pixel_size(int base_px, int depth);

// FreeType faces and their atlases. Not thread-safe; one per figure drawing.
class FontCache {
 public:
  FontCache();
  ~FontCache();
  FontCache(const FontCache&) = delete;
  FontCache& operator=(const FontCache&) = delete;

  // Lays out a markup label at a base pixel size (rasterising glyphs not yet in the atlas).
  TextLayout layout(std::string_view label, FontFace face, int pixel_size);

  // Lays out UTF-8 text as it is, without markup (names: "paper_fig2" keeps its underscore).
  TextLayout layout_plain(std::string_view text, FontFace face, int pixel_size);

  // The atlas of a face at an exact pixel size (created on first use).
  GlyphAtlas& atlas(FontFace face, int pixel_size);

  // All atlases made so far (for the GL backend to upload).
  std::vector<const GlyphAtlas*> atlases() const;

 private:
  TextLayout layout_runs(const std::vector<TextRun>& runs, FontFace face, int pixel_size);

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cardan::text
