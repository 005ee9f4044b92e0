// UTF-8, label markup and FreeType layout (no GL).
#include <catch2/catch.hpp>

#include "text/text.hpp"


using namespace cardan::text;

namespace {

// The runs as (text, depth-sign string) pairs, e.g. {"φ", ""}, {"1", "-"}.
std::vector<std::pair<std::string, std::string>> runs_of(const std::string& label) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const TextRun& r : parse_markup(label)) {
    std::string path;
    for (int p : r.path) path += p < 0 ? '-' : '+';
    out.emplace_back(encode_utf8(r.text), path);
  }
  return out;
}

using Runs = std::vector<std::pair<std::string, std::string>>;

}  // namespace

TEST_CASE("UTF-8 decodes and encodes back", "[plot][text]") {
  std::string s = "k = 35.005, \xCF\x86\xE2\x82\x81 \xF0\x9F\x98\x80";   // φ₁ and an emoji
  std::u32string u = decode_utf8(s);
  REQUIRE(u.size() == 16);
  CHECK(u[12] == U'\u03C6');
  CHECK(u[13] == U'\u2081');
  CHECK(u[15] == U'\U0001F600');
  CHECK(encode_utf8(u) == s);
}

TEST_CASE("malformed UTF-8 is refused with its offset", "[plot][text]") {
  CHECK_THROWS_WITH(decode_utf8("ab\xC3"), Catch::Contains("byte 2"));
  CHECK_THROWS_AS(decode_utf8("\xC0\xAF"), TextError);          // overlong '/'
  CHECK_THROWS_AS(decode_utf8("\xED\xA0\x80"), TextError);      // surrogate
  CHECK_THROWS_AS(decode_utf8("\x80"), TextError);
}

TEST_CASE("markup: Greek names, with or without backslash, and subscripts", "[plot][text]") {
  CHECK(runs_of("phi_1") == Runs{{"\xCF\x86", ""}, {"1", "-"}});
  CHECK(runs_of("\\phi_1") == runs_of("phi_1"));
  CHECK(runs_of("theta_2 [rad]") == Runs{{"\xCE\xB8", ""}, {"2", "-"}, {" [rad]", ""}});
  CHECK(runs_of("omega") == Runs{{"\xCF\x89", ""}});
  CHECK(runs_of("psi") == Runs{{"\xCF\x88", ""}});
  CHECK(runs_of("\\Omega") == Runs{{"\xCE\xA9", ""}});
  // Not whole words: left as typed.
  CHECK(runs_of("alphabet Phil") == Runs{{"alphabet Phil", ""}});
}

TEST_CASE("markup: groups, superscripts, nesting and escapes", "[plot][text]") {
  CHECK(runs_of("x_{max}") == Runs{{"x", ""}, {"max", "-"}});
  CHECK(runs_of("t_end") == Runs{{"t", ""}, {"end", "-"}});
  CHECK(runs_of("10^{-3}") == Runs{{"10", ""}, {"\xE2\x88\x92" "3", "+"}});
  CHECK(runs_of("e^{x_1}") == Runs{{"e", ""}, {"x", "+"}, {"1", "+-"}});
  CHECK(runs_of("a\\_b \\\\ \\{\\}") == Runs{{"a_b \\ {}", ""}});
  CHECK(runs_of("x_\\phi") == Runs{{"x", ""}, {"\xCF\x86", "-"}});
  CHECK(runs_of("-0.5 a-b") == Runs{{"\xE2\x88\x92" "0.5 a-b", ""}});
}

TEST_CASE("markup errors name the problem", "[plot][text]") {
  CHECK_THROWS_WITH(parse_markup("\\phy"), Catch::Contains("unknown name \\phy"));
  CHECK_THROWS_WITH(parse_markup("x_{1"), Catch::Contains("not closed"));
  CHECK_THROWS_WITH(parse_markup("x_"), Catch::Contains("nothing after"));
  CHECK_THROWS_WITH(parse_markup("a}"), Catch::Contains("unexpected"));
}

TEST_CASE("column names become labels with units", "[plot][text]") {
  CHECK(column_label("phi1") == "\\phi_{1}");
  CHECK(column_label("theta2") == "\\theta_{2}");
  CHECK(column_label("dtheta2") == "d\\theta_{2}/dt");
  CHECK(column_label("t") == "t");
  CHECK(column_label("x_1") == "x\\__{1}");   // markup characters in a name are escaped
  CHECK(column_unit("phi1") == "rad");
  CHECK(column_unit("dphi2") == "rad/s");
  CHECK(column_unit("t") == "s");
  CHECK(column_unit("energy") == "");
}

TEST_CASE("layout uses FreeType metrics at the exact pixel size", "[plot][text]") {
  FontCache fonts;
  TextLayout small = fonts.layout("0", FontFace::sans, 20);
  TextLayout big = fonts.layout("0", FontFace::sans, 40);
  // Rasterised at each size, not scaled: heights about double, atlases per size.
  double hs = small.ink_bottom - small.ink_top, hb = big.ink_bottom - big.ink_top;
  CHECK(hb / hs == Approx(2.0).margin(0.3));
  bool has20 = false, has40 = false;
  for (const GlyphAtlas* a : fonts.atlases()) {
    has20 |= a->pixel_size == 20;
    has40 |= a->pixel_size == 40;
  }
  CHECK(has20);
  CHECK(has40);
  // Digits sit on the baseline.
  CHECK(small.ink_bottom == 0);
}

TEST_CASE("kerning pulls A and V together", "[plot][text]") {
  FontCache fonts;
  double av = fonts.layout("AV", FontFace::sans, 40).advance;
  double a = fonts.layout("A", FontFace::sans, 40).advance;
  double v = fonts.layout("V", FontFace::sans, 40).advance;
  CHECK(av < a + v - 1);
}

TEST_CASE("subscripts are smaller and below the baseline, superscripts above", "[plot][text]") {
  FontCache fonts;
  TextLayout sub = fonts.layout("x_1", FontFace::sans, 40);
  TextLayout sup = fonts.layout("x^1", FontFace::sans, 40);
  REQUIRE(sub.glyphs.size() == 2);
  REQUIRE(sup.glyphs.size() == 2);
  const PlacedGlyph& s1 = sub.glyphs[1];
  CHECK(s1.atlas->pixel_size == script_pixel_size(40, 1));
  CHECK(s1.atlas->pixel_size == 28);
  CHECK(s1.y + s1.glyph->height > 0);      // its bottom is below the baseline
  const PlacedGlyph& p1 = sup.glyphs[1];
  CHECK(p1.y < sup.glyphs[0].y);           // its top is above the x's top
  CHECK(sub.descent > fonts.layout("x", FontFace::sans, 40).descent);
}

TEST_CASE("Greek and other faces render real glyphs", "[plot][text]") {
  FontCache fonts;
  for (FontFace f : {FontFace::sans, FontFace::serif, FontFace::mono, FontFace::sans_bold}) {
    TextLayout l = fonts.layout("\\phi\\theta\\omega\\psi", f, 24);
    REQUIRE(l.glyphs.size() == 4);
    for (const PlacedGlyph& g : l.glyphs) CHECK(g.glyph->index != 0);   // not .notdef
  }
}
