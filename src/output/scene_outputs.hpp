// Every output of a scene, end to end: what each needs is collected into one run plan (from all
// of the scene's outputs, so an output's bytes do not depend on --only), each point is integrated
// once (src/runs), then animations render into their frame sinks and figures into their files,
// all on one GL context. A scanmap draws the scene's [scan], computed here (once for all of
// them) or read from its `from` file; a sheet whose label names {verdict} gets each panel's
// chaos indicator, computed here; a basins figure the attractors of the [scan] plane, computed or
// read `from` `cardan attractors` files, and a basins movie one such figure per value of its movie
// key into frame sinks. Files a figure is drawn from, and each movie frame's scene, are checked
// before anything is drawn. `cardan render`, `render --write-hashes` and `check` all come here.
//
//   out/<scene>/<animation>/frame_000000.png ...     (frames = true, the default without video)
//   out/<scene>/<animation>.mp4 / .webm / .gif        (video = ...)
//   out/<scene>/<figure>.png / .pdf / .svg            (format = ..., default "png")
//   out/<scene>/<basins movie>/frame_000000.png ..., <basins movie>.mp4 ...   (movie = {...})
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "gl/context.hpp"
#include "render/animation.hpp"
#include "runs/runs.hpp"
#include "scene/spec.hpp"

namespace cardan::output {

struct SceneRenderOptions {
  std::string only;        // one output by name ("" = all)
  bool figures_only = false;  // `cardan figure`: the figure outputs only
  int threads = 2;         // PNG encoding threads
  int sweep_threads = 0;   // sweep, scan and indicator workers (0: balanced over all cores)
  bool quiet = false;      // no per-output lines on stderr
  bool verbose = false;    // a debug line with the number of integrations
  bool progress = false;   // frame progress on stderr
  bool resume = false;     // keep the complete frames of an interrupted render of the same scene
  bool force = false;      // with resume: render frames of another scene or build again instead of refusing
  bool png_only = false;   // `check`: only the PNG files (no video, PDF or SVG; an output without PNGs is skipped)
  // Called after each animation, e.g. for `render --bench`.
  // encode_seconds and bytes are summed over the animation's sinks (PNG frames and videos).
  std::function<void(const render::AnimationPlan&, const render::AnimationStats&, double encode_seconds,
                     std::uint64_t bytes)> on_animation;
  // Called after each figure file, with the seconds it took to write (layout shared, not counted).
  std::function<void(const std::filesystem::path&, double seconds)> on_figure_file;
};

struct SceneRender {
  std::vector<std::filesystem::path> files;  // every PNG written (what hash libraries hold), in output
                                             // order, frames in order
  std::vector<std::filesystem::path> others; // every video, PDF and SVG written, in output order
  std::vector<std::string> skipped;          // png_only: "<output>: why", outputs that write no PNG
  gl::ContextInfo gl;                        // the context the pixels came from
  int integrations = 0;                      // of the scene and its sweep
  int indicator_integrations = 0;            // with tangent dynamics: sheet labels, computed scans
};

// What every output of the scene needs from the runs (all of them, whatever --only picks).
runs::RunPlan scene_run_plan(const SceneSpec& spec);

// Renders the selected outputs of `spec` under `out_root`. Throws when the scene has no such
// output (or none named `only`); every output is checked before any is drawn.
SceneRender render_scene(const SceneSpec& spec, const std::filesystem::path& out_root, const SceneRenderOptions& options);

}  // namespace cardan::output
