// The HTML report of a check (`cardan check --report PATH`): one self-contained page, images
// embedded as base64 data: URIs, no scripts, no external files, so it can be attached to a CI run.
//
// At the top the overall verdict and the counts (passed by SHA-256, passed within the pixel
// tolerance, near, failed), the scene, library, baseline folder, tolerances and the render stacks
// of the library and of this run. Then a table with one row per output: verdict, SHA-256 equal,
// the pixels that differ and their fraction, the largest channel difference and where, the phash
// distance. Then, for the outputs that did not match an accepted SHA-256 exactly, the worst first
// (failures, then near, then passes within the pixel tolerance), the baseline, the new image and
// the amplified difference (compare.hpp: difference_image) side by side, scaled to the page width
// with pixels kept square-edged. Only the first kReportImageOutputs of them carry images, so the
// page grows with the frame size and not with the length of an animation that moved everywhere
// (about 24 x 3 PNGs at most); the others are rows of the table. Exact passes carry no images:
// there is nothing to see.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "hash/compare.hpp"

namespace cardan::hash {

inline constexpr std::size_t kReportImageOutputs = 24;

// The PNG files of one output, as bytes ("" when there is none or it is not embedded).
struct ReportImages {
  std::string baseline_png, new_png, difference_png;
};

struct ReportOutput {
  OutputCheck check;
  ReportImages images;
};

struct ReportHeader {
  std::string scene, library, baseline_dir;  // as given on the command line ("" baseline_dir: none)
  std::string library_stack, run_stack;      // RenderStack::label()s
  int phash_tolerance = 2;
  bool strict = false;                       // near is a failure
  PixelTolerance pixels;
};

// Which outputs the report shows images of: those not passed by SHA-256 (nor missing), failures
// first, then near, then pixel passes, each group in output order, at most `max_outputs`.
std::vector<bool> outputs_with_images(const std::vector<OutputCheck>& checks,
                                      std::size_t max_outputs = kReportImageOutputs);

// The page.
std::string report_html(const ReportHeader& header, const std::vector<ReportOutput>& outputs);

// RFC 4648 base64 of `bytes`, with padding, no line breaks.
std::string base64(std::string_view bytes);

}  // namespace cardan::hash
