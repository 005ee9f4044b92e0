#include "output/figure_file.hpp"

#include <chrono>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "gl/context.hpp"
#include "image/png.hpp"
#include "output/pdf_info.hpp"

namespace cardan::output {

namespace {

std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  return {std::istreambuf_iterator<char>(in), {}};
}

// The text of an SVG's <metadata id="cardan-record"> element, character references decoded.
std::optional<std::string> svg_record(const std::string& svg) {
  const std::string open = "<metadata id=\"cardan-record\">";
  const std::size_t at = svg.find(open);
  if (at == std::string::npos) return std::nullopt;
  const std::size_t begin = at + open.size(), end = svg.find("</metadata>", begin);
  if (end == std::string::npos) return std::nullopt;
  std::string text;
  for (std::size_t i = begin; i < end; ++i) {
    if (svg[i] != '&') {
      text += svg[i];
      continue;
    }
    const std::size_t semi = svg.find(';', i);
    if (semi == std::string::npos || semi > end) return std::nullopt;
    const std::string ref = svg.substr(i + 1, semi - i - 1);
    if (ref == "amp") text += '&';
    else if (ref == "lt") text += '<';
    else if (ref == "gt") text += '>';
    else if (ref == "quot") text += '"';
    else if (ref == "apos") text += '\'';
    else return std::nullopt;
    i = semi;
  }
  return text;
}

}  // namespace

void PngFigure::write(const plot::FigureLayout& layout, double dpi, const io::Provenance& provenance) {
  const image::Rgba8 im = plotter_.draw(layout.draw);
  image::PngOptions o;
  o.dpi = dpi;
  o.text = io::png_text_chunks(provenance);
  image::write_png(path_, im, o);
}

void VectorFigure::write(const plot::FigureLayout& layout, double dpi, const io::Provenance& provenance) {
  plot::VectorOptions o;
  o.metadata = vector_metadata(provenance, title_);
  plot::write_vector_figure(layout.draw, dpi, format_, path_, o);
}

void write_figure(const plot::Figure& figure, std::span<FigureSink* const> sinks, const io::Provenance& provenance,
                  const std::function<void(const FigureSink&, double seconds)>& written) {
  plot::FontCache fonts;
  const plot::FigureLayout layout = plot::layout_figure(figure, fonts);
  for (FigureSink* sink : sinks) {
    const auto t0 = std::chrono::steady_clock::now();
    sink->write(layout, figure.dpi, provenance);
    if (written) written(*sink, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
}

void write_figure_png(const plot::Figure& figure, const std::filesystem::path& png, plot::GlPlotter& plotter,
                      const io::Provenance& provenance) {
  PngFigure sink(png, plotter);
  FigureSink* const sinks[] = {&sink};
  write_figure(figure, sinks, provenance);
}

plot::VectorMetadata vector_metadata(const io::Provenance& provenance, const std::string& title) {
  plot::VectorMetadata m;
  m.title = title;
  m.creator = "cardan " + provenance.version;
  m.subject = "scene " + provenance.scene + ", fingerprint " + provenance.fingerprint;
  m.record = io::record_text(provenance);
  return m;
}

std::optional<io::Provenance> figure_provenance(const std::filesystem::path& path, const std::string& head) {
  const std::string file = read_all(path);
  if (looks_like_pdf(head)) {
    const std::optional<PdfInfo> info = read_pdf_info(file, path.string());
    if (!info) return std::nullopt;
    const auto keywords = info->find("Keywords");
    return keywords == info->end() ? std::nullopt : io::from_record_text(keywords->second);
  }
  const std::optional<std::string> record = svg_record(file);
  return record ? io::from_record_text(*record) : std::nullopt;
}

bool looks_like_pdf(const std::string& head) { return head.rfind("%PDF-", 0) == 0; }

bool looks_like_svg(const std::string& head) {
  const std::size_t first = head.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return false;
  return head.compare(first, 5, "<?xml") == 0 || head.compare(first, 4, "<svg") == 0;
}

void write_figure_file(const std::filesystem::path& path, const plot::Figure& figure, const io::Provenance& provenance,
                       const std::string& title) {
  const std::string ext = path.extension().string();
  if (ext == ".pdf" || ext == ".svg") {
    VectorFigure sink(path, ext == ".pdf" ? plot::VectorFormat::pdf : plot::VectorFormat::svg, title);
    FigureSink* const sinks[] = {&sink};
    write_figure(figure, sinks, provenance);
    return;
  }
  gl::Context context;
  plot::GlPlotter plotter;
  write_figure_png(figure, path, plotter, provenance);
}

}  // namespace cardan::output
