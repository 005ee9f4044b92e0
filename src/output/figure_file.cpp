#include "output/figure_file.hpp"

#include "image/png.hpp"
#include "plot/layout.hpp"

namespace cardan::output {

void write_figure_png(const plot::Figure& figure, const std::filesystem::path& png, plot::GlPlotter& plotter,
                      const io::Provenance& provenance) {
  plot::FontCache fonts;
  const plot::FigureLayout layout = plot::layout_figure(figure, fonts);
  const image::Rgba8 im = plotter.draw(layout.draw);
  image::PngOptions o;
  o.dpi = figure.dpi;
  o.text = io::png_text_chunks(provenance);
  image::write_png(png, im, o);
}

}  // namespace cardan::output
