// PDF and SVG figures [vector]: checked by decoding the files with other tools (poppler's
// pdftotext, pdffonts, pdfimages, pdftoppm and pdftocairo; libxml2's xmllint), against the layout
// that was written and (tagged [gl]) against the GL render of the same figure.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "hash/imagehash.hpp"
#include "hash/pillow.hpp"
#include "image/png.hpp"
#include "plot/gl_plot.hpp"
#include "plot/vector_plot.hpp"
#include "gl/context.hpp"

using namespace cardan;
using namespace cardan::plot;
using namespace cardan::text;

namespace {

namespace fs = std::filesystem;

// A folder of this process's own, removed at exit.
fs::path scratch() {
  struct Folder {
    fs::path path = fs::temp_directory_path() / ("cardan_vector_test-" + std::to_string(::getpid()));
    Folder() { fs::create_directories(path); }
    ~Folder() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  };
  static Folder folder;
  return folder.path;
}

// Runs a shell command and returns its standard output; fails the test on a non-zero exit.
std::string run(const std::string& command) {
  FILE* pipe = ::popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  int status = ::pclose(pipe);
  INFO(command);
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
  return out;
}

std::string quoted(const fs::path& p) {
  std::string q = "'";
  q += p.string();
  q += "'";
  return q;
}

// A markup label as the characters it draws (what a text extractor should give back).
std::string plain(const std::string& markup) {
  std::u32string text;
  for (const TextRun& r : parse_markup(markup)) text += r.text;
  return encode_utf8(text);
}

// The words of a text, split at white space.
std::vector<std::string> words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

const std::string kTitle = "Double link: \\phi_1(\\theta_1), \\omega = 0.5 rad/s";

// The paper's three panels from synthetic data: a time history (two lines, one dashed, with a
// legend), a phase plot and a scatter map of `points` points.
Figure paper_figure(int points) {
  Figure f;
  f.width = 2400;
  f.height = 900;
  f.dpi = 300;
  f.rows = 1;
  f.columns = 3;
  f.title = kTitle;
  Panel ts;
  ts.x.label = "t";
  ts.x.unit = "s";
  ts.y.label = "\\phi_1, \\theta_1";
  ts.y.unit = "rad";
  Series phi, theta;
  phi.name = "\\phi_1";
  theta.name = "\\theta_1";
  theta.dash = {3, 2};
  for (int i = 0; i <= 400; ++i) {
    double t = 0.25 * i;
    phi.x.push_back(t);
    phi.y.push_back(0.3 * std::cos(0.37 * t) * std::exp(-0.01 * t));
    theta.x.push_back(t);
    theta.y.push_back(0.2 * std::sin(0.61 * t));
  }
  ts.series = {phi, theta};
  Panel phase;
  phase.x.label = "\\theta_1";
  phase.x.unit = "rad";
  phase.y.label = "\\phi_1";
  phase.y.unit = "rad";
  Series orbit;
  orbit.x = theta.y;
  orbit.y = phi.y;
  phase.series = {orbit};
  Panel map;
  map.x.label = "\\theta_2";
  map.x.unit = "rad";
  map.y.label = "\\phi_2";
  map.y.unit = "rad";
  map.corner_label = "k = 35.005";
  Series dots;
  dots.kind = SeriesKind::scatter;
  dots.point_size = 1.2;
  for (int i = 0; i < points; ++i) {
    double a = 2 * std::numbers::pi * i * 0.6180339887, r = 1 + (i % 5) * 0.4;
    dots.x.push_back(r * std::cos(a));
    dots.y.push_back(0.5 * r * std::sin(a));
  }
  map.series = {dots};
  f.panels = {ts, phase, map};
  return f;
}

// The nine-panel sheet of the benchmark: 3000 x 2000 px, 35000 standard-map points per panel.
Figure dense_sheet() {
  Figure f;
  f.width = 3000;
  f.height = 2000;
  f.dpi = 300;
  f.rows = f.columns = 3;
  f.title = "Poincar\xC3\xA9 maps \\phi_2(\\theta_2)";
  f.share_x = f.share_y = Share::all;
  const double pi = std::numbers::pi;
  for (int i = 0; i < 9; ++i) {
    Panel p;
    p.x.label = "\\theta_2";
    p.y.label = "\\phi_2";
    Series s;
    s.kind = SeriesKind::scatter;
    s.point_size = 0.6;
    double k = 0.6 + 0.15 * i;
    for (int o = 0; o < 50; ++o) {
      double pm = -pi + 2 * pi * (o + 0.5) / 50, q = 0.3 + 0.05 * o;
      for (int n = 0; n < 700; ++n) {
        pm = std::remainder(pm + k * std::sin(q), 2 * pi);
        q = std::remainder(q + pm, 2 * pi);
        s.x.push_back(q);
        s.y.push_back(pm);
      }
    }
    p.series = {s};
    f.panels.push_back(p);
  }
  return f;
}

// The images pdfimages lists (type "image", not their soft masks), as the rows of its table.
std::vector<std::vector<std::string>> pdf_images(const fs::path& pdf) {
  std::istringstream in(run("pdfimages -list " + quoted(pdf)));
  std::vector<std::vector<std::string>> out;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cols = words(line);
    if (cols.size() > 2 && cols[2] == "image") out.push_back(cols);
  }
  return out;
}

gl::Context& context() {
  static gl::Context ctx;
  return ctx;
}

}  // namespace


namespace {

// The trimmed, non-empty lines of a text.
std::vector<std::string> lines(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) {
    std::size_t a = line.find_first_not_of(" \t"), b = line.find_last_not_of(" \t");
    if (a != std::string::npos) out.push_back(line.substr(a, b - a + 1));
  }
  return out;
}

// Every text the figure shows, as characters: the title, axis labels with units, tick labels,
// legend entries and corner labels.
std::vector<std::string> shown_texts(const Figure& f, const FigureLayout& l) {
  std::vector<std::string> out{plain(f.title)};
  for (std::size_t i = 0; i < f.panels.size(); ++i) {
    const Panel& p = f.panels[i];
    for (const Axis* a : {&p.x, &p.y}) out.push_back(plain(a->label + " [" + a->unit + "]"));
    for (const auto* ticks : {&l.panels[i].x_ticks, &l.panels[i].y_ticks})
      for (const Tick& t : *ticks)
        if (t.major && !t.label.empty()) out.push_back(plain(t.label));
    for (const Series& s : p.series)
      if (!s.name.empty()) out.push_back(plain(s.name));
    if (!p.corner_label.empty()) out.push_back(plain(p.corner_label));
  }
  return out;
}

struct Word {
  std::string text;
  double x0, y0, x1, y1;   // pt, y down
};

// pdftotext -bbox: every word with its box.
std::vector<Word> pdf_words(const fs::path& pdf) {
  std::string xml = run("pdftotext -bbox " + quoted(pdf) + " -");
  static const std::regex word(
      R"re(<word xMin="([^"]+)" yMin="([^"]+)" xMax="([^"]+)" yMax="([^"]+)">([^<]*)</word>)re");
  std::vector<Word> out;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), word); it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    out.push_back({m[5], std::stod(m[1]), std::stod(m[2]), std::stod(m[3]), std::stod(m[4])});
  }
  return out;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// 256-bit phash (imagehash hash_size 16) of an image, in hex.
std::string phash256(const image::Rgba8& im) { return hash::to_hex(hash::phash(hash::luma_from_rgba8(im), 16)); }

// Luma 0 (black) .. 255 (white) of pixel (x, y).
int luma(const image::Rgba8& im, int x, int y) {
  const std::uint8_t* p = &im.pixels[(static_cast<std::size_t>(y) * im.width + x) * 4];
  return (p[0] * 299 + p[1] * 587 + p[2] * 114) / 1000;
}

// A one-page PDF rendered at `dpi` by poppler's pdftoppm (its own rasteriser, Splash) or
// pdftocairo (cairo's).
image::Rgba8 render_pdf(const fs::path& pdf, double dpi, const std::string& tool = "pdftoppm") {
  fs::path stem = pdf;
  stem.replace_extension();
  stem += "-" + tool;
  run(tool + " -r " + std::to_string(dpi) + " -png -singlefile " + quoted(pdf) + " " + quoted(stem));
  return image::read_png(stem.string() + ".png");
}

}  // namespace

TEST_CASE("a PDF figure's text is real text: pdftotext reads every label, Greek letters included", "[plot][vector]") {
  const fs::path dir = scratch();
  Figure f = paper_figure(3000);
  FontCache fonts;
  FigureLayout l = layout_figure(f, fonts);
  write_vector_figure(l.draw, f.dpi, VectorFormat::pdf, dir / "paper.pdf");
  std::vector<std::string> text = lines(run("pdftotext " + quoted(dir / "paper.pdf") + " -"));
  std::vector<std::string> expected = shown_texts(f, l);
  CHECK(expected.size() > 25);
  for (const std::string& e : expected) {
    INFO(e);
    CHECK(std::find(text.begin(), text.end(), e) != text.end());
  }
  CHECK(plain(f.title) == "Double link: \u03C61(\u03B81), \u03C9 = 0.5 rad/s");
  // The fonts are embedded as subsets, with a map back to Unicode.
  std::vector<std::string> fonts_table = lines(run("pdffonts " + quoted(dir / "paper.pdf")));
  REQUIRE(fonts_table.size() > 2);
  for (std::size_t k = 2; k < fonts_table.size(); ++k) {
    std::vector<std::string> cols = words(fonts_table[k]);
    INFO(fonts_table[k]);
    REQUIRE(cols.size() >= 6);
    CHECK(cols[0].ends_with("+DejaVuSans"));
    CHECK(cols[cols.size() - 5] == "yes");   // emb
    CHECK(cols[cols.size() - 4] == "yes");   // sub
    CHECK(cols[cols.size() - 3] == "yes");   // uni
  }
}

TEST_CASE("PDF glyphs start at the pen positions of the layout, vertical labels rotated", "[plot][vector]") {
  const fs::path dir = scratch();
  Figure f = paper_figure(300);
  FontCache fonts;
  FigureLayout l = layout_figure(f, fonts);
  write_vector_figure(l.draw, f.dpi, VectorFormat::pdf, dir / "pen.pdf");
  std::vector<Word> ws = pdf_words(dir / "pen.pdf");
  const double s = 72.0 / f.dpi;
  int horizontal = 0, vertical = 0;
  for (const DrawCmd& c : l.draw.commands) {
    const auto* t = std::get_if<TextCmd>(&c);
    if (!t || t->layout.glyphs.empty()) continue;
    const std::string first = encode_utf8(std::u32string(1, t->layout.glyphs[0].glyph->code));
    // The word that begins this text: its pen start at the origin, the baseline across its box.
    bool found = false;
    for (const Word& w : ws) {
      if (!w.text.starts_with(first)) continue;
      if (!t->vertical)
        found = found || (std::abs(w.x0 - t->x * s) < 0.01 && w.y0 < t->y * s && t->y * s < w.y1);
      else
        found = found || (std::abs(w.y1 - t->y * s) < 0.01 && w.x0 < t->x * s && t->x * s < w.x1);
    }
    INFO("text starting with " << first << " at " << t->x << ", " << t->y << (t->vertical ? " vertical" : ""));
    CHECK(found);
    ++(t->vertical ? vertical : horizontal);
  }
  CHECK(horizontal > 20);
  CHECK(vertical == 3);
}

TEST_CASE("a PDF figure rendered at its dpi is the GL render: same size, phash within a few bits", "[plot][vector][gl]") {
  const fs::path dir = scratch();
  Figure f = paper_figure(3000);   // the scatter layer goes in as an image, the rest as vectors
  FontCache fonts;
  FigureLayout l;
  const std::string gl_hash = phash256(render_figure(f, l, fonts, &context()));
  write_vector_figure(l.draw, f.dpi, VectorFormat::pdf, dir / "same.pdf");
  image::Rgba8 splash = render_pdf(dir / "same.pdf", f.dpi);
  image::Rgba8 cairo = render_pdf(dir / "same.pdf", f.dpi, "pdftocairo");
  REQUIRE(splash.width == f.width);
  REQUIRE(splash.height == f.height);
  // pdftoppm (Splash) snaps line edges to whole pixels (the 3.3 px frame is drawn 4 px wide) and
  // draws images one pixel larger; pdftocairo draws what the file says.
  CHECK(hash::hamming_distance(gl_hash, phash256(splash)) <= 10);
  CHECK(hash::hamming_distance(gl_hash, phash256(cairo)) <= 3);
  // The comparison sees a missing layer: the same list without its scatter points is far off.
  DrawList no_points = l.draw;
  std::erase_if(no_points.commands, [](const DrawCmd& c) { return std::holds_alternative<MarkersCmd>(c); });
  write_vector_figure(no_points, f.dpi, VectorFormat::pdf, dir / "no_points.pdf");
  CHECK(hash::hamming_distance(gl_hash, phash256(render_pdf(dir / "no_points.pdf", f.dpi))) > 16);
}

TEST_CASE("an SVG figure is well-formed XML at the page size, with every glyph used from its font", "[plot][vector]") {
  const fs::path dir = scratch();
  Figure f = paper_figure(3000);
  FontCache fonts;
  FigureLayout l = layout_figure(f, fonts);
  const fs::path svg = dir / "paper.svg";
  write_vector_figure(l.draw, f.dpi, VectorFormat::svg, svg);
  run("xmllint --noout " + quoted(svg));
  auto xpath = [&](const std::string& expr) {
    std::string v = run("xmllint --xpath \"" + expr + "\" " + quoted(svg));
    return v.substr(0, v.find_last_not_of('\n') + 1);
  };
  CHECK(xpath("string(/*/@width)") == "576pt");    // 2400 px at 300 dpi
  CHECK(xpath("string(/*/@height)") == "216pt");
  // cairo draws text as <use> of one <symbol> outline per glyph of the font subset; symbol 0 of a
  // subset is the font's .notdef, which a character missing from the font would show.
  const std::string glyph_use = "//*[local-name()='use'][starts-with(@*[local-name()='href'], '#glyph')]";
  std::size_t placed = 0;
  for (const DrawCmd& c : l.draw.commands)
    if (const auto* t = std::get_if<TextCmd>(&c)) placed += t->layout.glyphs.size();
  CHECK(std::stoul(xpath("count(" + glyph_use + ")")) == placed);
  CHECK(xpath("count(" + glyph_use + "[not(substring(@*[local-name()='href'], 2) = //*[local-name()='symbol']/@id)])") == "0");
  CHECK(xpath("count(" + glyph_use + "[substring-after(@*[local-name()='href'], '-') = '0'])") == "0");
  // Horizontal texts start at their origins (pt = px * 72 / dpi).
  const std::string text = read_text(svg);
  static const std::regex use_at(R"re(<use xlink:href="#glyph[0-9]+-[0-9]+" x="([-0-9.]+)" y="([-0-9.]+)"/>)re");
  std::vector<std::pair<double, double>> at;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), use_at); it != std::sregex_iterator(); ++it)
    at.emplace_back(std::stod((*it)[1]), std::stod((*it)[2]));
  const double s = 72.0 / f.dpi;
  for (const DrawCmd& c : l.draw.commands) {
    const auto* t = std::get_if<TextCmd>(&c);
    if (!t || t->vertical || t->layout.glyphs.empty()) continue;
    INFO("text at " << t->x << ", " << t->y);
    CHECK(std::any_of(at.begin(), at.end(), [&](const auto& p) {
      return std::abs(p.first - t->x * s) < 0.01 && std::abs(p.second - t->y * s) < 0.01;
    }));
  }
  // The 3000 scatter points are one image of the plot area's pixels, at 0.24 pt per pixel.
  const Rect& plot = l.panels[2].plot;
  CHECK(xpath("count(//*[local-name()='image'])") == "1");
  CHECK(xpath("string(//*[local-name()='image']/@width)") ==
        std::to_string(static_cast<int>(std::ceil(plot.x1) - std::floor(plot.x0))));
  CHECK(xpath("string(//*[local-name()='use'][starts-with(@*[local-name()='href'], '#image')]/@transform)")
            .starts_with("matrix(0.24,0,0,0.24,"));
}

TEST_CASE("metadata: the PDF's Info dictionary as pdfinfo reads it, the SVG's title, desc and metadata as XML", "[plot][vector]") {
  const fs::path dir = scratch();
  Figure f = paper_figure(100);
  FontCache fonts;
  FigureLayout l = layout_figure(f, fonts);
  VectorOptions o;
  o.metadata.title = "swing/fig (\\phi)";
  o.metadata.creator = "cardan 9.9";
  o.metadata.subject = "scene a.toml, fingerprint 00ff";
  // Lines, quotes, brackets, markup characters and a non-ASCII letter.
  o.metadata.record = "cardan: 9.9\nresolved: output[0].title = \"<b> & (\\omega)\"\nresolved: t = \"\u00e9\"\n";
  const fs::path pdf = dir / "meta.pdf", svg = dir / "meta.svg";
  write_vector_figure(l.draw, f.dpi, VectorFormat::pdf, pdf, o);
  write_vector_figure(l.draw, f.dpi, VectorFormat::svg, svg, o);
  // pdfinfo prints each entry on one line, so the record's lines come back as they are.
  const std::string info = run("pdfinfo " + quoted(pdf));
  CHECK_THAT(info, Catch::Contains("Title:           swing/fig (\\phi)\n"));
  CHECK_THAT(info, Catch::Contains("Creator:         cardan 9.9\n"));
  CHECK_THAT(info, Catch::Contains("Subject:         scene a.toml, fingerprint 00ff\n"));
  CHECK_THAT(info, Catch::Contains("Keywords:        " + o.metadata.record));
  run("xmllint --noout " + quoted(svg));
  auto xpath = [&](const std::string& expr) { return run("xmllint --xpath \"" + expr + "\" " + quoted(svg)); };
  CHECK(xpath("string(/*/*[local-name()='title'])") == o.metadata.title + "\n");
  CHECK(xpath("string(/*/*[local-name()='desc'])") == o.metadata.subject + "\n");
  CHECK(xpath("string(/*/*[local-name()='metadata'][@id='cardan-record'])") == "\n" + o.metadata.record + "\n");
}

TEST_CASE("a scatter layer above the threshold is one image at the figure's dpi, below it vector discs", "[plot][vector]") {
  const fs::path dir = scratch();
  Figure f;
  f.width = 900;
  f.height = 600;
  f.dpi = 300;
  Panel p;
  Series dots;
  dots.kind = SeriesKind::scatter;
  dots.point_size = 3;   // 12.5 px
  dots.auto_color = false;
  const int n = 2500;
  for (int i = 0; i < n; ++i) {   // rings of radius 1 to 2.6 around an empty centre
    double a = 2 * std::numbers::pi * i * 0.6180339887, r = 1 + (i % 5) * 0.4;
    dots.x.push_back(r * std::cos(a));
    dots.y.push_back(r * std::sin(a));
  }
  p.series = {dots};
  f.panels = {p};
  FontCache fonts;
  FigureLayout l = layout_figure(f, fonts);
  const PanelGeometry& g = l.panels[0];
  std::vector<image::Rgba8> renders;
  for (std::size_t threshold : {std::size_t(n - 1), std::size_t(n)}) {
    const bool raster = threshold < n;
    INFO("threshold " << threshold);
    const fs::path pdf = dir / (raster ? "raster.pdf" : "discs.pdf");
    write_vector_figure(l.draw, f.dpi, VectorFormat::pdf, pdf, {.raster_threshold = threshold, .metadata = {}});
    std::vector<std::vector<std::string>> images = pdf_images(pdf);
    if (raster) {
      REQUIRE(images.size() == 1);
      CHECK(std::stoi(images[0][3]) == static_cast<int>(std::ceil(g.plot.x1) - std::floor(g.plot.x0)));
      CHECK(std::stoi(images[0][4]) == static_cast<int>(std::ceil(g.plot.y1) - std::floor(g.plot.y0)));
      CHECK(images[0][12] == "300");   // x-ppi
      CHECK(images[0][13] == "300");
    } else {
      CHECK(images.empty());
    }
    // Either way the points are where the data map to, and the centre of the rings is empty.
    image::Rgba8 im = render_pdf(pdf, f.dpi, "pdftocairo");
    for (int i = 0; i < n; i += 97)
      CHECK(luma(im, static_cast<int>(g.px(dots.x[i])), static_cast<int>(g.py(dots.y[i]))) < 60);
    CHECK(luma(im, static_cast<int>(g.px(0)), static_cast<int>(g.py(0))) > 250);
    renders.push_back(std::move(im));
  }
  // And the image is the discs, pixel for pixel but for anti-aliasing (0.26 here; a shift of the
  // image by one pixel gives 2.4).
  double diff = 0;
  for (std::size_t k = 0; k < renders[0].pixels.size(); ++k)
    diff += std::abs(renders[0].pixels[k] - renders[1].pixels[k]);
  CHECK(diff / renders[0].pixels.size() < 0.8);
}

TEST_CASE("a nine-panel sheet of 35000 points per panel is a small PDF", "[plot][vector]") {
  const fs::path dir = scratch();
  Figure f = dense_sheet();
  FontCache fonts;
  FigureLayout l = layout_figure(f, fonts);
  write_vector_figure(l.draw, f.dpi, VectorFormat::pdf, dir / "sheet.pdf");
  CHECK(fs::file_size(dir / "sheet.pdf") < 5'000'000);
  std::vector<std::vector<std::string>> images = pdf_images(dir / "sheet.pdf");
  CHECK(images.size() == 9);
  std::string text = run("pdftotext " + quoted(dir / "sheet.pdf") + " -");
  CHECK(text.find("Poincar\xC3\xA9 maps \u03C62(\u03B82)") != std::string::npos);
}

TEST_CASE("vector figures are written whole or not at all, and errors name the file", "[plot][vector]") {
  const fs::path dir = scratch() / "atomic";
  fs::remove_all(dir);
  fs::create_directories(dir);
  Figure f = paper_figure(100);
  FontCache fonts;
  FigureLayout l = layout_figure(f, fonts);
  const fs::path out = dir / "sub" / "fig.pdf";
  write_vector_figure(l.draw, f.dpi, VectorFormat::pdf, out);   // creates the folder
  CHECK(read_text(out).starts_with("%PDF-"));
  CHECK(std::distance(fs::directory_iterator(dir / "sub"), fs::directory_iterator()) == 1);
  // A failure while drawing (no font) leaves the old file as it was and no temporary.
  const std::string before = read_text(out);
  const char* old_dir = std::getenv("CARDAN_FONT_DIR");
  const std::string saved = old_dir ? old_dir : "";
  ::setenv("CARDAN_FONT_DIR", (dir / "no-fonts").c_str(), 1);
  try {
    write_vector_figure(l.draw, f.dpi, VectorFormat::pdf, out);
    FAIL("no error without fonts");
  } catch (const VectorError& e) {
    CHECK(std::string(e.what()).find(out.string()) != std::string::npos);
    CHECK(std::string(e.what()).find("no-fonts") != std::string::npos);
  }
  if (old_dir) ::setenv("CARDAN_FONT_DIR", saved.c_str(), 1);
  else ::unsetenv("CARDAN_FONT_DIR");
  CHECK(read_text(out) == before);
  CHECK(std::distance(fs::directory_iterator(dir / "sub"), fs::directory_iterator()) == 1);
  // A folder that cannot be made.
  std::ofstream(dir / "plain_file") << "x";
  const fs::path bad = dir / "plain_file" / "fig.svg";
  try {
    write_vector_figure(l.draw, f.dpi, VectorFormat::svg, bad);
    FAIL("no error for a file as folder");
  } catch (const VectorError& e) {
    CHECK(std::string(e.what()).find(bad.string()) != std::string::npos);
  }
  CHECK_THROWS_AS(write_vector_figure(l.draw, 0, VectorFormat::pdf, dir / "x.pdf"), std::invalid_argument);
  CHECK_THROWS_AS(write_vector_figure(DrawList{}, 300, VectorFormat::pdf, dir / "x.pdf"), std::invalid_argument);
  CHECK(!fs::exists(dir / "x.pdf"));
}

TEST_CASE("with SOURCE_DATE_EPOCH a rewritten PDF is the same bytes, dated then", "[plot][vector]") {
  const fs::path dir = scratch();
  Figure f = paper_figure(2500);
  FontCache fonts;
  FigureLayout l = layout_figure(f, fonts);
  ::setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
  write_vector_figure(l.draw, f.dpi, VectorFormat::pdf, dir / "a.pdf");
  write_vector_figure(l.draw, f.dpi, VectorFormat::pdf, dir / "b.pdf");
  ::setenv("SOURCE_DATE_EPOCH", "yesterday", 1);
  CHECK_THROWS_WITH(write_vector_figure(l.draw, f.dpi, VectorFormat::pdf, dir / "c.pdf"),
                    Catch::Contains("SOURCE_DATE_EPOCH") && Catch::Contains("c.pdf"));
  ::unsetenv("SOURCE_DATE_EPOCH");
  CHECK(read_text(dir / "a.pdf") == read_text(dir / "b.pdf"));
  CHECK(run("pdfinfo -isodates " + quoted(dir / "a.pdf")).find("2023-11-14T22:13:20Z") != std::string::npos);
}
