// Rendering every output of a scene into a folder, for hash libraries and checks: the animation
// frames (render/animation.hpp) and the figure PNGs (plot/figure_data.hpp), with the render stack
// the pixels depend on.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "hash/library.hpp"
#include "render/animation.hpp"
#include "scene/spec.hpp"

namespace cardan::app {

struct SceneRenderOptions {
  std::string only;       // one output by name ("" = all)
  int threads = 2;        // PNG encoding threads
  int sweep_threads = 0;  // sweep workers (0: balanced over all cores, run_sweep)
  bool quiet = false;     // no per-output lines on stderr
  bool progress = false;  // frame progress on stderr (render/animation.hpp)
  bool resume = false;    // keep complete frames of an interrupted render (render/animation.hpp)
  bool record_stack = false;  // fill SceneRender::stack (opens a GL context to ask)
  // Called after each animation, e.g. for `render --bench`.
  std::function<void(const render::AnimationPlan&, const render::AnimationStats&)> on_animation;
};

struct SceneRender {
  std::vector<std::filesystem::path> files;  // every PNG written, in output order, frames in order
  hash::RenderStack stack;                   // GL and CPU of this run, with record_stack
};

// Renders the animation and figure outputs of `spec` under `out_root` (<out>/<scene>/...): every
// output is planned and its keys checked before any is drawn. Throws when the scene has no such
// output (or none named `only`, or `only` names an output of another kind).
SceneRender render_scene_outputs(const SceneSpec& spec, const std::filesystem::path& out_root,
                                 const SceneRenderOptions& options);

// The sha256 and 256-bit phash of each file, named by its path relative to `out_root` ('/' separated).
std::vector<hash::RenderedHash> hash_rendered(const std::vector<std::filesystem::path>& files,
                                              const std::filesystem::path& out_root);

// Copies each file to <dir>/<its path relative to out_root>, the layout of a library's `file`
// entries (for `cardan check --baseline-dir`), each through a temporary name renamed when complete.
// With keep_existing, files already in `dir` are left as they are. Returns how many were copied.
std::size_t copy_baseline_images(const std::vector<std::filesystem::path>& files, const std::filesystem::path& out_root,
                                 const std::filesystem::path& dir, bool keep_existing);

}  // namespace cardan::app
