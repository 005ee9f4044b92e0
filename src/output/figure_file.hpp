// The figure sink: a plot::Figure laid out once and written in each format asked for: PNG drawn
// by GL (with its dpi in pHYs), and the provenance of the run in the file's own metadata.
#pragma once

#include <filesystem>
#include <vector>

#include "io/provenance.hpp"
#include "plot/figure.hpp"
#include "plot/gl_plot.hpp"

namespace cardan::output {

// Writes `figure` to `png` (through a temporary name) with `plotter` (its context current).
void write_figure_png(const plot::Figure& figure, const std::filesystem::path& png, plot::GlPlotter& plotter,
                      const io::Provenance& provenance);

}  // namespace cardan::output
