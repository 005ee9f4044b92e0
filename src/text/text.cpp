// Text layout: markup -> runs at script levels -> FreeType glyphs placed on integer pixels.
//
// Sizes and shifts: a run at nesting depth d is rasterised at round(size * 0.7^d) px (its own
// exact size, so it stays crisp). Each subscript level moves the baseline down by 0.22 of the
// parent's size, each superscript up by 0.42 of it (roughly TeX's \scriptstyle placement).
// Pen positions are kept in floating point; each bitmap is put at the rounded pen position,
// which with hinted (integer) advances and grid-fitted kerning is exact.
#include "text/text.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <utility>

#include <ft2build.h>
#include FT_FREETYPE_H

namespace cardan::text {

namespace {

constexpr double kScriptScale = 0.7;
constexpr double kSubShift = 0.22;
constexpr double kSupShift = 0.42;

struct NamedSymbol {
  const char* name;
  char32_t code;
};

// Greek letters (also recognised as bare whole words) followed by symbols (backslash only).
constexpr NamedSymbol kGreek[] = {
    {"alpha", U'\u03B1'},   {"beta", U'\u03B2'},  {"gamma", U'\u03B3'},   {"delta", U'\u03B4'},
    {"epsilon", U'\u03B5'}, {"zeta", U'\u03B6'},  {"eta", U'\u03B7'},     {"theta", U'\u03B8'},
    {"vartheta", U'\u03D1'}, {"iota", U'\u03B9'}, {"kappa", U'\u03BA'},   {"lambda", U'\u03BB'},
    {"mu", U'\u03BC'},      {"nu", U'\u03BD'},    {"xi", U'\u03BE'},      {"pi", U'\u03C0'},
    {"rho", U'\u03C1'},     {"sigma", U'\u03C3'}, {"tau", U'\u03C4'},     {"upsilon", U'\u03C5'},
    {"phi", U'\u03C6'},     {"varphi", U'\u03C6'}, {"chi", U'\u03C7'},    {"psi", U'\u03C8'},
    {"omega", U'\u03C9'},   {"Gamma", U'\u0393'}, {"Delta", U'\u0394'},   {"Theta", U'\u0398'},
    {"Lambda", U'\u039B'},  {"Xi", U'\u039E'},    {"Pi", U'\u03A0'},      {"Sigma", U'\u03A3'},
    {"Upsilon", U'\u03A5'}, {"Phi", U'\u03A6'},   {"Psi", U'\u03A8'},     {"Omega", U'\u03A9'},
};

constexpr NamedSymbol kSymbols[] = {
    {"pm", U'\u00B1'},    {"times", U'\u00D7'}, {"cdot", U'\u00B7'}, {"deg", U'\u00B0'},
    {"infty", U'\u221E'}, {"minus", U'\u2212'}, {"approx", U'\u2248'}, {"le", U'\u2264'},
    {"ge", U'\u2265'},    {"partial", U'\u2202'},
};

bool is_ascii_letter(char32_t c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool is_ascii_digit(char32_t c) { return c >= '0' && c <= '9'; }
bool is_alnum(char32_t c) { return is_ascii_letter(c) || is_ascii_digit(c); }

// The Greek letter named `name`, or 0.
char32_t greek(std::u32string_view name) {
  for (const auto& g : kGreek) {
    std::string_view n = g.name;
    if (n.size() == name.size() && std::equal(n.begin(), n.end(), name.begin())) return g.code;
  }
  return 0;
}

// The letter or symbol named `name` after a backslash, or 0.
char32_t named(std::u32string_view name) {
  if (char32_t c = greek(name)) return c;
  for (const auto& s : kSymbols) {
    std::string_view n = s.name;
    if (n.size() == name.size() && std::equal(n.begin(), n.end(), name.begin())) return s.code;
  }
  return 0;
}

class MarkupParser {
 public:
  MarkupParser(std::u32string_view text, std::string_view original) : s_(text), original_(original) {}

  std::vector<TextRun> parse() {
    std::size_t i = 0;
    parse_range(i, s_.size(), {});
    flush();
    return std::move(runs_);
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw TextError("label \"" + std::string(original_) + "\": " + why);
  }

  void emit(char32_t c, const std::vector<int>& path) {
    if (path != cur_path_) {
      flush();
      cur_path_ = path;
    }
    cur_.push_back(c);
  }

  void flush() {
    if (!cur_.empty()) runs_.push_back(TextRun{std::move(cur_), cur_path_});
    cur_.clear();
  }

  // Index of the '}' closing the '{' at `open`.
  std::size_t matching_brace(std::size_t open, std::size_t end) const {
    int depth = 0;
    for (std::size_t j = open; j < end; ++j) {
      if (s_[j] == '\\') {
        ++j;
        continue;
      }
      if (s_[j] == '{') ++depth;
      if (s_[j] == '}' && --depth == 0) return j;
    }
    fail("'{' is not closed");
  }

  // Parses s_[i, end) at script path `path`, leaving i at end.
  void parse_range(std::size_t& i, std::size_t end, const std::vector<int>& path) {
    while (i < end) {
      char32_t c = s_[i];
      if (c == '\\') {
        ++i;
        if (i >= end) fail("a '\\' at the end");
        char32_t e = s_[i];
        if (e == '\\' || e == '_' || e == '^' || e == '{' || e == '}') {
          emit(e, path);
          ++i;
          continue;
        }
        std::size_t j = i;
        while (j < end && is_ascii_letter(s_[j])) ++j;
        std::u32string_view name = s_.substr(i, j - i);
        char32_t sym = name.empty() ? 0 : named(name);
        if (!sym) fail("unknown name \\" + encode_utf8(name.empty() ? s_.substr(i, 1) : name));
        emit(sym, path);
        i = j;
      } else if (c == '_' || c == '^') {
        std::vector<int> sub = path;
        sub.push_back(c == '_' ? -1 : +1);
        ++i;
        if (i >= end) fail(std::string("'") + static_cast<char>(c) + "' with nothing after it");
        if (s_[i] == '{') {
          std::size_t close = matching_brace(i, end);
          std::size_t k = i + 1;
          parse_range(k, close, sub);
          i = close + 1;
        } else if (s_[i] == '\\') {
          std::size_t j = i + 1;
          while (j < end && is_ascii_letter(s_[j])) ++j;
          if (j == i + 1) j = std::min(end, i + 2);
          std::size_t k = i;
          parse_range(k, j, sub);
          i = j;
        } else if (is_alnum(s_[i])) {
          std::size_t j = i;
          while (j < end && is_alnum(s_[j])) ++j;
          std::size_t k = i;
          parse_range(k, j, sub);
          i = j;
        } else {
          fail(std::string("'") + static_cast<char>(c) + "' must be followed by {...}, letters or digits");
        }
      } else if (c == '{' || c == '}') {
        fail("unexpected '" + std::string(1, static_cast<char>(c)) + "' (write \\{ or \\} for the character)");
      } else if (is_ascii_letter(c)) {
        std::size_t j = i;
        while (j < end && is_ascii_letter(s_[j])) ++j;
        // Whole word only: not glued to letters before (the run started at a non-letter).
        char32_t g = greek(s_.substr(i, j - i));
        if (g) {
          emit(g, path);
        } else {
          for (std::size_t k = i; k < j; ++k) emit(s_[k], path);
        }
        i = j;
      } else if (c == '-' && i + 1 < end && (is_ascii_digit(s_[i + 1]) || s_[i + 1] == '.') &&
                 (i == 0 || s_[i - 1] == ' ' || s_[i - 1] == '(' || s_[i - 1] == '=' || s_[i - 1] == '[' ||
                  s_[i - 1] == ',' || s_[i - 1] == '{')) {
        emit(U'\u2212', path);
        ++i;
      } else {
        emit(c, path);
        ++i;
      }
    }
  }

  std::u32string_view s_;
  std::string_view original_;
  std::vector<TextRun> runs_;
  std::u32string cur_;
  std::vector<int> cur_path_;
};

const char* ft_error_name(FT_Error e) {
  const char* s = FT_Error_String(e);
  return s ? s : "FreeType error";
}

}  // namespace

std::u32string decode_utf8(std::string_view text) {
  std::u32string out;
  out.reserve(text.size());
  auto bad = [&](std::size_t at) -> std::u32string {
    throw TextError("malformed UTF-8 at byte " + std::to_string(at) + " of \"" + std::string(text) + "\"");
  };
  for (std::size_t i = 0; i < text.size();) {
    auto b0 = static_cast<unsigned char>(text[i]);
    int n = 0;
    char32_t cp = 0;
    if (b0 < 0x80) {
      cp = b0;
      n = 1;
    } else if ((b0 & 0xE0) == 0xC0) {
      cp = b0 & 0x1F;
      n = 2;
    } else if ((b0 & 0xF0) == 0xE0) {
      cp = b0 & 0x0F;
      n = 3;
    } else if ((b0 & 0xF8) == 0xF0) {
      cp = b0 & 0x07;
      n = 4;
    } else {
      return bad(i);
    }
    if (i + n > text.size()) return bad(i);
    for (int k = 1; k < n; ++k) {
      auto b = static_cast<unsigned char>(text[i + k]);
      if ((b & 0xC0) != 0x80) return bad(i + k);
      cp = (cp << 6) | (b & 0x3F);
    }
    // Overlong forms, surrogates and out-of-range values are malformed too.
    static constexpr char32_t kMin[5] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < kMin[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return bad(i);
    out.push_back(cp);
    i += n;
  }
  return out;
}

std::string encode_utf8(std::u32string_view text) {
  std::string out;
  for (char32_t c : text) {
    if (c < 0x80) {
      out.push_back(static_cast<char>(c));
    } else if (c < 0x800) {
      out.push_back(static_cast<char>(0xC0 | (c >> 6)));
      out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
    } else if (c < 0x10000) {
      out.push_back(static_cast<char>(0xE0 | (c >> 12)));
      out.push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3F)));
      out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
    } else {
      out.push_back(static_cast<char>(0xF0 | (c >> 18)));
      out.push_back(static_cast<char>(0x80 | ((c >> 12) & 0x3F)));
      out.push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3F)));
      out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
    }
  }
  return out;
}

std::vector<TextRun> parse_markup(std::string_view label) {
  std::u32string text = decode_utf8(label);
  return MarkupParser(text, label).parse();
}

std::string column_label(std::string_view column) {
  std::string_view name = column;
  bool rate = false;
  if (name.size() > 1 && name[0] == 'd' && (name.substr(1).starts_with("phi") || name.substr(1).starts_with("theta") ||
                                            name.substr(1).starts_with("psi"))) {
    rate = true;
    name.remove_prefix(1);
  }
  std::size_t digits = name.size();
  while (digits > 0 && std::isdigit(static_cast<unsigned char>(name[digits - 1]))) --digits;
  std::string stem(name.substr(0, digits));
  std::string index(name.substr(digits));
  std::u32string ustem = decode_utf8(stem);
  std::string out = greek(ustem) ? "\\" + stem : stem;
  // Keep a name that is not a Greek stem literal (escape markup characters in it).
  if (!greek(ustem)) {
    std::string esc;
    for (char c : stem) {
      if (c == '_' || c == '^' || c == '\\' || c == '{' || c == '}') esc.push_back('\\');
      esc.push_back(c);
    }
    out = esc;
  }
  if (!index.empty()) out += "_{" + index + "}";
  return rate ? "d" + out + "/dt" : out;
}

std::string column_unit(std::string_view column) {
  if (column == "t") return "s";
  std::string_view name = column;
  bool rate = false;
  if (name.size() > 1 && name[0] == 'd') {
    rate = true;
    name.remove_prefix(1);
  }
  if (name.starts_with("phi") || name.starts_with("theta") || name.starts_with("psi")) return rate ? "rad/s" : "rad";
  return "";
}

std::filesystem::path font_file(FontFace face) {
  std::filesystem::path dir = "/usr/share/fonts/truetype/dejavu";
  if (const char* env = std::getenv("CARDAN_FONT_DIR"); env && *env) dir = env;
  switch (face) {
    case FontFace::sans: return dir / "DejaVuSans.ttf";
    case FontFace::sans_bold: return dir / "DejaVuSans-Bold.ttf";
    case FontFace::serif: return dir / "DejaVuSerif.ttf";
    case FontFace::mono: return dir / "DejaVuSansMono.ttf";
  }
  return dir / "DejaVuSans.ttf";
}

int script_pixel_size(int base_px, int depth) {
  return std::max(4, static_cast<int>(std::lround(base_px * std::pow(kScriptScale, depth))));
}

struct FontCache::Impl {
  FT_Library library = nullptr;
  std::map<FontFace, FT_Face> faces;
  std::map<FontFace, int> face_size;                       // pixel size currently set on the face
  std::map<std::pair<FontFace, int>, GlyphAtlas> atlases;  // std::map: stable addresses

  FT_Face face(FontFace f) {
    auto it = faces.find(f);
    if (it != faces.end()) return it->second;
    std::filesystem::path file = font_file(f);
    FT_Face ft = nullptr;
    if (FT_Error e = FT_New_Face(library, file.c_str(), 0, &ft))
      throw TextError("cannot open font " + file.string() + ": " + ft_error_name(e) +
                      " (install fonts-dejavu-core, or set CARDAN_FONT_DIR)");
    faces[f] = ft;
    face_size[f] = 0;
    return ft;
  }

  // The face with its size set to px.
  FT_Face sized(FontFace f, int px) {
    FT_Face ft = face(f);
    if (face_size[f] != px) {
      if (FT_Error e = FT_Set_Pixel_Sizes(ft, 0, static_cast<FT_UInt>(px)))
        throw TextError("cannot set font size " + std::to_string(px) + " px: " + ft_error_name(e));
      face_size[f] = px;
    }
    return ft;
  }

  GlyphAtlas& atlas(FontFace f, int px) {
    auto key = std::make_pair(f, px);
    auto it = atlases.find(key);
    if (it != atlases.end()) return it->second;
    FT_Face ft = sized(f, px);
    static std::atomic<std::uint64_t> next_id{1};
    GlyphAtlas& a = atlases[key];
    a.id = next_id++;
    a.face = f;
    a.pixel_size = px;
    a.width = std::clamp(px * 24, 256, 2048);
    a.height = std::clamp(px * 6, 64, 2048);
    a.coverage.assign(static_cast<std::size_t>(a.width) * a.height, 0);
    a.ascender = ft->size->metrics.ascender / 64.0;
    a.descender = ft->size->metrics.descender / 64.0;
    a.line_height = ft->size->metrics.height / 64.0;
    return a;
  }

  // Rasterises c into the atlas (once) and returns it.
  const Glyph& glyph(FontFace f, GlyphAtlas& a, char32_t c) {
    auto it = a.glyphs.find(c);
    if (it != a.glyphs.end()) return it->second;
    FT_Face ft = sized(f, a.pixel_size);
    FT_UInt index = FT_Get_Char_Index(ft, c);
    if (FT_Error e = FT_Load_Glyph(ft, index, FT_LOAD_TARGET_LIGHT | FT_LOAD_RENDER))
      throw TextError("cannot render glyph U+" + std::to_string(static_cast<unsigned>(c)) + ": " + ft_error_name(e));
    const FT_GlyphSlot slot = ft->glyph;
    const FT_Bitmap& bm = slot->bitmap;
    Glyph g;
    g.index = index;
    g.code = c;
    g.width = static_cast<int>(bm.width);
    g.height = static_cast<int>(bm.rows);
    g.bearing_x = slot->bitmap_left;
    g.bearing_y = slot->bitmap_top;
    g.advance = slot->advance.x / 64.0;
    if (g.width > 0 && g.height > 0) {
      const int pad = 1;
      if (a.shelf_x + g.width + pad > a.width) {
        a.shelf_x = 0;
        a.shelf_y += a.shelf_h + pad;
        a.shelf_h = 0;
      }
      while (a.shelf_y + g.height + pad > a.height) {  // grow downwards; old rows keep their place
        a.height *= 2;
        a.coverage.resize(static_cast<std::size_t>(a.width) * a.height, 0);
      }
      g.atlas_x = a.shelf_x;
      g.atlas_y = a.shelf_y;
      for (int row = 0; row < g.height; ++row) {
        const unsigned char* src = bm.buffer + static_cast<std::ptrdiff_t>(row) * bm.pitch;
        std::memcpy(&a.coverage[static_cast<std::size_t>(g.atlas_y + row) * a.width + g.atlas_x], src,
                    static_cast<std::size_t>(g.width));
      }
      a.shelf_x += g.width + pad;
      a.shelf_h = std::max(a.shelf_h, g.height);
      ++a.revision;
    }
    return a.glyphs.emplace(c, g).first->second;
  }

  // Grid-fitted kerning between two glyphs at the atlas's size, px.
  double kerning(FontFace f, int px, unsigned left, unsigned right) {
    FT_Face ft = sized(f, px);
    if (!FT_HAS_KERNING(ft) || left == 0 || right == 0) return 0;
    FT_Vector delta{0, 0};
    if (FT_Get_Kerning(ft, left, right, FT_KERNING_DEFAULT, &delta) != 0) return 0;
    return delta.x / 64.0;
  }
};

FontCache::FontCache() : impl_(std::make_unique<Impl>()) {
  if (FT_Error e = FT_Init_FreeType(&impl_->library))
    throw TextError(std::string("cannot start FreeType: ") + ft_error_name(e));
}

FontCache::~FontCache() {
  for (auto& [f, face] : impl_->faces) FT_Done_Face(face);
  FT_Done_FreeType(impl_->library);
}

GlyphAtlas& FontCache::atlas(FontFace face, int pixel_size) { return impl_->atlas(face, pixel_size); }

std::vector<const GlyphAtlas*> FontCache::atlases() const {
  std::vector<const GlyphAtlas*> out;
  for (const auto& [key, a] : impl_->atlases) out.push_back(&a);
  return out;
}

TextLayout FontCache::layout(std::string_view label, FontFace face, int pixel_size) {
  return layout_runs(parse_markup(label), face, pixel_size);
}

TextLayout FontCache::layout_plain(std::string_view text, FontFace face, int pixel_size) {
  return layout_runs({TextRun{decode_utf8(text), {}}}, face, pixel_size);
}

TextLayout FontCache::layout_runs(const std::vector<TextRun>& runs, FontFace face, int pixel_size) {
  if (pixel_size < 1) throw TextError("font size must be at least 1 px");
  TextLayout out;
  double pen = 0;
  bool any_ink = false;
  GlyphAtlas& base = impl_->atlas(face, pixel_size);
  out.ascent = base.ascender;
  out.descent = -base.descender;
  for (const TextRun& run : runs) {
    // Baseline shift (down positive) and size of this nesting path.
    double shift = 0;
    int parent = pixel_size;
    for (std::size_t d = 0; d < run.path.size(); ++d) {
      shift += run.path[d] < 0 ? kSubShift * parent : -kSupShift * parent;
      parent = script_pixel_size(pixel_size, static_cast<int>(d) + 1);
    }
    int px = script_pixel_size(pixel_size, static_cast<int>(run.path.size()));
    GlyphAtlas& a = impl_->atlas(face, px);
    int baseline = static_cast<int>(std::lround(shift));
    out.ascent = std::max(out.ascent, a.ascender - baseline);
    out.descent = std::max(out.descent, -a.descender + baseline);
    unsigned prev = 0;
    for (char32_t c : run.text) {
      const Glyph& g = impl_->glyph(face, a, c);
      pen += impl_->kerning(face, px, prev, g.index);
      prev = g.index;
      if (g.width > 0 && g.height > 0) {
        PlacedGlyph p;
        p.atlas = &a;
        p.glyph = &g;
        p.x = static_cast<int>(std::lround(pen)) + g.bearing_x;
        p.y = baseline - g.bearing_y;
        if (!any_ink) {
          out.ink_left = p.x;
          out.ink_top = p.y;
          out.ink_right = p.x + g.width;
          out.ink_bottom = p.y + g.height;
          any_ink = true;
        } else {
          out.ink_left = std::min(out.ink_left, p.x);
          out.ink_top = std::min(out.ink_top, p.y);
          out.ink_right = std::max(out.ink_right, p.x + g.width);
          out.ink_bottom = std::max(out.ink_bottom, p.y + g.height);
        }
        out.glyphs.push_back(p);
      }
      pen += g.advance;
    }
  }
  out.advance = pen;
  return out;
}

}  // namespace cardan::text
