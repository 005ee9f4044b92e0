// The figure sinks: a plot::Figure laid out once (write_figure) and written in each format asked
// for, by one FigureSink per file, with the run's provenance in the file's own metadata:
//
//   PngFigure     GL (plot::GlPlotter): dpi in pHYs, the record in tEXt chunks (io::png_text_chunks)
//   VectorFigure  PDF or SVG through cairo (plot::write_vector_figure): text as text, dense
//                 scatter layers as one image at the figure's dpi
//
// Vector metadata. PDF: the Info dictionary, where every PDF tool looks (pdfinfo, a viewer's
// document properties): /Title "<scene>/<output>", /Creator "cardan <version>", /Subject
// "scene <file>, fingerprint <hex>", /Keywords the record (io::record_text). SVG: <title>,
// <desc> (the subject) and <metadata id="cardan-record"> with the record, after the root's start
// tag. `cardan info` reads them back (figure_provenance; the PDF through pdf_info.hpp).
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "io/provenance.hpp"
#include "plot/figure.hpp"
#include "plot/gl_plot.hpp"
#include "plot/layout.hpp"
#include "plot/vector_plot.hpp"

namespace cardan::output {

// One file of a figure.
class FigureSink {
 public:
  virtual ~FigureSink() = default;
  // Writes the laid-out figure (its fonts alive) at `dpi`, through a temporary name.
  virtual void write(const plot::FigureLayout& layout, double dpi, const io::Provenance& provenance) = 0;
  virtual const std::filesystem::path& path() const = 0;
};

class PngFigure final : public FigureSink {
 public:
  // `plotter` (its GL context current when writing) must outlive the sink.
  PngFigure(std::filesystem::path path, plot::GlPlotter& plotter) : path_(std::move(path)), plotter_(plotter) {}
  void write(const plot::FigureLayout& layout, double dpi, const io::Provenance& provenance) override;
  const std::filesystem::path& path() const override { return path_; }

 private:
  std::filesystem::path path_;
  plot::GlPlotter& plotter_;
};

class VectorFigure final : public FigureSink {
 public:
  // `title` names the figure in the file's metadata ("<scene>/<output>").
  VectorFigure(std::filesystem::path path, plot::VectorFormat format, std::string title)
      : path_(std::move(path)), format_(format), title_(std::move(title)) {}
  void write(const plot::FigureLayout& layout, double dpi, const io::Provenance& provenance) override;
  const std::filesystem::path& path() const override { return path_; }

 private:
  std::filesystem::path path_;
  plot::VectorFormat format_;
  std::string title_;
};

// Lays `figure` out once and writes it into every sink, in order; `written` (if given) is told
// each sink and the seconds its file took (the layout not counted).
void write_figure(const plot::Figure& figure, std::span<FigureSink* const> sinks, const io::Provenance& provenance,
                  const std::function<void(const FigureSink&, double seconds)>& written = {});

// Writes `figure` to `png` (through a temporary name) with `plotter` (its context current).
void write_figure_png(const plot::Figure& figure, const std::filesystem::path& png, plot::GlPlotter& plotter,
                      const io::Provenance& provenance);

// Writes `figure` to `path` as PNG (in a GL context of its own), PDF or SVG, by the extension;
// `title` names it in a vector file's metadata.
void write_figure_file(const std::filesystem::path& path, const plot::Figure& figure, const io::Provenance& provenance,
                       const std::string& title);

// The metadata a vector figure is written with (see above).
plot::VectorMetadata vector_metadata(const io::Provenance& provenance, const std::string& title);

// The record of a PDF or SVG figure cardan wrote (its first bytes in `head` tell which); nullopt
// when it has none. Throws std::runtime_error naming the file when it cannot be read or parsed.
std::optional<io::Provenance> figure_provenance(const std::filesystem::path& path, const std::string& head);

// Whether a file's first bytes are a PDF's ("%PDF-") or an SVG's (an XML declaration or "<svg").
bool looks_like_pdf(const std::string& head);
bool looks_like_svg(const std::string& head);

}  // namespace cardan::output
