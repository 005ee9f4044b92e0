// The vector backend of the 2D plots: a DrawList (layout.hpp) written as a PDF or SVG file by
// cairo, for journals and LaTeX. The page is the figure's physical size (its pixels at its dpi:
// 1800 x 1200 px at 300 dpi is a 6 x 4 inch page). Fills, strokes and markers are vector paths;
// text is real text: the glyphs the layout placed, shown by cairo from the same DejaVu file at
// the same size, embedded as a font subset, so a PDF's text can be selected, searched and read
// by pdftotext (cairo's SVG draws glyphs as <symbol> outlines: scalable, not selectable).
// A scatter layer of many points goes in as one image at the figure's dpi, as matplotlib's
// rasterized=True does, so a sheet of dense Poincare maps stays small and quick to open.
#pragma once

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "plot/layout.hpp"

namespace cardan::plot {

enum class VectorFormat { pdf, svg };

// What the file says about itself (UTF-8 text; empty entries are left out).
//   PDF: the Info dictionary: /Title, /Creator, /Subject, /Keywords (the record).
//   SVG: <title> and <desc> (the subject), and <metadata id="cardan-record"> holding the record
//        as text, right after the root element's start tag; cairo's SVG has no metadata of its own.
struct VectorMetadata {
  std::string title;
  std::string creator = "cardan";
  std::string subject;
  std::string record;        // machine-readable text, e.g. the run's provenance lines
};

struct VectorOptions {
  // A MarkersCmd with more points than this is drawn into an image at the figure's dpi (inside
  // its clip rectangle) and placed in the file as that image; at most this many, as vector discs.
  std::size_t raster_threshold = 2000;
  VectorMetadata metadata;
};

class VectorError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes `list` to `path` as a page of list.width x list.height px at `dpi` (72 / dpi points per
// px), via a temporary name in the same folder renamed when cairo has finished without error.
// The FontCache that laid the list out must be alive. Throws VectorError naming the file (or
// std::invalid_argument for a list without size or a dpi <= 0); on failure no file is left at
// `path` other than one that was already there. The same list gives the same bytes, but for a
// PDF's creation date: set SOURCE_DATE_EPOCH (seconds since 1970) to fix it too.
void write_vector_figure(const DrawList& list, double dpi, VectorFormat format, const std::filesystem::path& path,
                         const VectorOptions& options = {});

}  // namespace cardan::plot
