// Figures of real scenes (scenes/paper_fig2.toml, scenes/kseries.toml with few periods) written
// by output::render_scene as PNG, PDF and SVG in one run ([gl]): the PDF's text read back by
// pdftotext (title, panel titles, axis labels, tick labels, corner labels), the PDF rendered by
// pdftoppm at the figure's dpi against the PNG (256-bit phash), the SVG as XML, the provenance
// of each file as `cardan info` reads it; and the PDF Info reader on a PDF 1.5 object stream.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include "run_cardan.hpp"
#include "hash/hash_file.hpp"
#include "hash/imagehash.hpp"
#include "image/png.hpp"
#include "io/provenance.hpp"
#include "output/figure_file.hpp"
#include "output/pdf_info.hpp"
#include "output/scene_outputs.hpp"
#include "plot/figure_output.hpp"
#include "runs/runs.hpp"
#include "scene/scene.hpp"
#include "text/text.hpp"

#include "work_dir.hpp"

namespace fs = std::filesystem;
using namespace cardan;

namespace {

fs::path work_dir(const std::string& name) { return cardan::testing::work_dir("cardan_figure_files_test", name); }

std::string run(const std::string& command) {
  FILE* pipe = ::popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  const int status = ::pclose(pipe);
  INFO(command);
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
  return out;
}

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// The trimmed, non-empty lines of a text.
std::vector<std::string> lines(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) {
    const std::size_t a = line.find_first_not_of(" \t"), b = line.find_last_not_of(" \t");
    if (a != std::string::npos) out.push_back(line.substr(a, b - a + 1));
  }
  return out;
}

// A markup label as the characters it draws.
std::string plain(const std::string& markup) {
  std::u32string t;
  for (const text::TextRun& r : text::parse_markup(markup)) t += r.text;
  return text::encode_utf8(t);
}

SceneSpec scene(const std::string& file, std::vector<std::string> set) {
  set.push_back("output[0].format=[\"png\", \"pdf\", \"svg\"]");
  return load_scene(fs::path(CARDAN_SOURCE_DIR) / "scenes" / file, set);
}

// The figure render_scene draws for output 0, built again through the same public steps, for
// the tick labels its layout chose.
plot::Figure figure_of(const SceneSpec& spec) {
  const runs::SceneRuns runs(spec);
  const runs::Results results = runs.run(output::scene_run_plan(spec));
  return plot::build_figure(spec, spec.outputs[0], plot::figure_data(spec, spec.outputs[0], results));
}

std::vector<std::string> tick_labels(const plot::Figure& f) {
  text::FontCache fonts;
  const plot::FigureLayout l = plot::layout_figure(f, fonts);
  std::vector<std::string> out;
  for (const plot::PanelGeometry& g : l.panels)
    for (const auto& [ticks, shown] : {std::pair{&g.x_ticks, g.x_labels}, std::pair{&g.y_ticks, g.y_labels}})
      for (const plot::Tick& t : *ticks)
        if (shown && t.major && !t.label.empty()) out.push_back(plain(t.label));
  return out;
}

struct Written {
  fs::path png, pdf, svg;
  output::SceneRender render;
};

Written write(const SceneSpec& spec, const std::string& name) {
  const fs::path out = work_dir(spec.name);
  output::SceneRenderOptions o;
  o.figures_only = true;
  o.quiet = true;
  Written w;
  w.render = output::render_scene(spec, out, o);
  const fs::path base = out / spec.name / name;
  w.png = fs::path(base).replace_extension(".png");
  w.pdf = fs::path(base).replace_extension(".pdf");
  w.svg = fs::path(base).replace_extension(".svg");
  return w;
}

std::string phash256_png(const fs::path& png) { return hash::hash_png_file(png, 16).phash; }

// Checks the files of one figure: the sets of files, texts, pixels, provenance; prints the sizes.
void check_files(const SceneSpec& spec, const Written& w, const std::vector<std::string>& texts, int max_bits) {
  CHECK(w.render.files == std::vector<fs::path>{w.png});
  CHECK(w.render.others == (std::vector<fs::path>{w.pdf, w.svg}));
  const std::vector<std::string> text = lines(run("pdftotext " + quoted(w.pdf) + " -"));
  for (const std::string& t : texts) {
    INFO("text " << t);
    CHECK(std::find(text.begin(), text.end(), t) != text.end());
  }
  // pdftoppm (poppler's own rasteriser) at the figure's dpi: the PNG's size and picture.
  const double dpi = spec.outputs[0].figure.style.dpi;
  const fs::path stem = fs::path(w.pdf).replace_extension("");
  run("pdftoppm -r " + std::to_string(dpi) + " -png -singlefile " + quoted(w.pdf) + " " + quoted(fs::path(stem.string() + "-ppm")));
  const fs::path raster = stem.string() + "-ppm.png";
  const image::Rgba8 a = image::read_png(w.png), b = image::read_png(raster);
  CHECK(b.width == a.width);
  CHECK(b.height == a.height);
  const int bits = hash::hamming_distance(phash256_png(w.png), phash256_png(raster));
  std::printf("figure files: %s: png %ju bytes, pdf %ju bytes, svg %ju bytes; pdftoppm -r %g vs png: phash %d of 256 bits\n",
              spec.name.c_str(), static_cast<std::uintmax_t>(fs::file_size(w.png)), static_cast<std::uintmax_t>(fs::file_size(w.pdf)),
              static_cast<std::uintmax_t>(fs::file_size(w.svg)), dpi, bits);
  CHECK(bits <= max_bits);
  run("xmllint --noout " + quoted(w.svg));
  // Every file records the same run.
  const io::Provenance png = io::from_png_text_chunks(image::read_png_text(w.png));
  for (const fs::path& f : {w.pdf, w.svg}) {
    INFO(f);
    const std::string head = testing::read_file(f).substr(0, 8);
    const std::optional<io::Provenance> p = output::figure_provenance(f, head);
    REQUIRE(p);
    CHECK(p->fingerprint == png.fingerprint);
    CHECK(p->version == png.version);
    CHECK(p->scene == png.scene);
    CHECK(p->fields == png.fields);
    CHECK(p->resolved == png.resolved);
  }
  // The PDF's Info dictionary as poppler reads it.
  const std::string info = run("pdfinfo " + quoted(w.pdf));
  CHECK_THAT(info, Catch::Contains("Title:           " + spec.name + "/" + spec.outputs[0].name + "\n"));
  CHECK_THAT(info, Catch::Contains("Creator:         cardan " + png.version + "\n"));
  CHECK_THAT(info, Catch::Contains("Subject:         scene " + png.scene + ", fingerprint " + png.fingerprint + "\n"));
}

}  // namespace

TEST_CASE("paper_fig2 as PNG, PDF and SVG: titles, labels and ticks as text, the PNG's picture, one provenance", "[plot][vector][gl]") {
  const SceneSpec spec = scene("paper_fig2.toml", {"poincare.periods=2000", "poincare.transient=200"});
  const Written w = write(spec, "fig2");
  std::vector<std::string> texts{"time history", "phase plot", "Poincare map, 2\u03C0/\u03C9", "t [s]", "\u03C61 [rad]",
                                 "\u03B81 [rad]"};
  const std::vector<std::string> ticks = tick_labels(figure_of(spec));
  CHECK(ticks.size() > 15);
  texts.insert(texts.end(), ticks.begin(), ticks.end());
  check_files(spec, w, texts, 10);
}

TEST_CASE("the k-series sheet as PNG, PDF and SVG: the title, every k with its verdict, the PNG's picture", "[plot][vector][gl]") {
  const SceneSpec spec = scene("kseries.toml", {"poincare.periods=600", "poincare.transient=100", "output[0].indicator_periods=600"});
  const Written w = write(spec, "sheet");
  // The title as the scene writes it, its fields filled in and its markup drawn (t_n: n below).
  const std::string title = plain(*spec.outputs[0].figure.style.title);
  CHECK(title == "Double link, \u03C9 = 0.5: Poincare maps \u03C62(\u03B82) at tn = n 2\u03C0/\u03C9, n = 100 .. 599");
  std::vector<std::string> texts{title, "\u03B82 [rad]", "\u03C62 [rad]"};
  // Each panel says its k and MEGNO's verdict: "k = 34.5, chaotic" (which one is the chaos tests'
  // business; here, that the label is drawn as text and names one of the two).
  const std::vector<std::string> pdf_text = lines(run("pdftotext " + quoted(w.pdf) + " -"));
  for (const char* k : {"33", "33.5", "34", "34.5", "35.005", "36", "36.5", "37", "37.5"}) {
    const std::string regular = std::string("k = ") + k + ", regular", chaotic = std::string("k = ") + k + ", chaotic";
    const bool has_regular = std::find(pdf_text.begin(), pdf_text.end(), regular) != pdf_text.end();
    INFO("panel label of k = " << k);
    CHECK(has_regular != (std::find(pdf_text.begin(), pdf_text.end(), chaotic) != pdf_text.end()));
    texts.push_back(has_regular ? regular : chaotic);
  }
  SceneSpec unlabelled = spec;   // the ticks do not depend on the labels, which need the indicators
  unlabelled.outputs[0].figure.label = "k = {}";
  unlabelled.outputs[0].figure.panel_indicator.reset();
  const std::vector<std::string> ticks = tick_labels(figure_of(unlabelled));
  CHECK(ticks.size() > 10);
  texts.insert(texts.end(), ticks.begin(), ticks.end());
  check_files(spec, w, texts, 10);
}

TEST_CASE("the PDF Info reader: literal and UTF-16 strings, the newest trailer, a compressed object stream", "[plot][vector]") {
  // A hand-made PDF whose Info dictionary is object 7, first as a plain object, replaced by an
  // incremental update whose object 7 sits in a deflated object stream (as PDF 1.5 writers do).
  std::string body = "7 0 obj\n<< /Title (old \\(one\\)) >>\nendobj\ntrailer\n<< /Size 8 /Info 7 0 R >>\n";
  const std::string utf16 = "<FEFF0061000A03C6D835DC00>";   // "a\n", phi, and U+1D400 (a surrogate pair)
  const std::string object = "<< /Title (new \\(t\\) \\\\ \\101\\\nend) /Keywords " + utf16 + " /Count 3 /Kids [1 0 R << /X (y) >>] /Creator (cardan 1.0) >>";
  const std::string stream_text = "7 0 " + object;
  const std::string header = "7 0 ";
  std::vector<unsigned char> deflated(compressBound(stream_text.size()));
  uLongf n = deflated.size();
  REQUIRE(compress(deflated.data(), &n, reinterpret_cast<const Bytef*>(stream_text.data()), stream_text.size()) == Z_OK);
  body += "9 0 obj\n<< /Type /ObjStm /N 1 /First " + std::to_string(header.size()) + " /Filter /FlateDecode /Length " +
          std::to_string(n) + " >>\nstream\n" + std::string(reinterpret_cast<const char*>(deflated.data()), n) +
          "\nendstream\nendobj\n<< /Type /XRef /Size 10 /Info 7 0 R /Root 1 0 R >>\n%%EOF\n";
  const std::optional<output::PdfInfo> info = output::read_pdf_info("%PDF-1.5\n" + body, "made.pdf");
  REQUIRE(info);
  CHECK(info->at("Title") == "new (t) \\ Aend");
  CHECK(info->at("Keywords") == "a\n\u03C6\U0001D400");
  CHECK(info->at("Creator") == "cardan 1.0");
  CHECK(info->count("Count") == 0);
  // Plain (cairo 1.16), and missing.
  const std::optional<output::PdfInfo> plain_info = output::read_pdf_info("%PDF-1.5\n" + body.substr(0, body.find("9 0 obj")), "plain.pdf");
  REQUIRE(plain_info);
  CHECK(plain_info->at("Title") == "old (one)");
  CHECK_FALSE(output::read_pdf_info("%PDF-1.4\n1 0 obj << >> endobj\ntrailer << /Size 2 >>\n", "none.pdf"));
  CHECK_THROWS_WITH(output::read_pdf_info("%PDF-1.4\ntrailer << /Info 4 0 R >>\n", "broken.pdf"),
                    Catch::Contains("broken.pdf") && Catch::Contains("object 4"));
}
