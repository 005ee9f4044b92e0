// Rendering every output of a scene into a folder, for hash libraries and checks: the animation
// frames (render/animation.hpp) and the figure PNGs (plot/figure_data.hpp), with the render stack
// the pixels depend on.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "hash/library.hpp"
#include "scene/spec.hpp"

namespace cardan::app {

struct SceneRenderOptions {
  std::string only;       // one output by name ("" = all)
  int threads = 2;        // PNG encoding threads
  int sweep_threads = 0;  // sweep workers (0: balanced over all cores, run_sweep)
  bool quiet = false;     // no per-output lines on stderr
};

struct SceneRender {
  std::vector<std::filesystem::path> files;  // every PNG written, in output order, frames in order
  hash::RenderStack stack;                   // GL and CPU of this run
};

// Renders the animation and figure outputs of `spec` under `out_root` (<out>/<scene>/...).
// Throws when the scene has no such output (or none named `only`).
SceneRender render_scene_outputs(const SceneSpec& spec, const std::filesystem::path& out_root,
                                 const SceneRenderOptions& options);

// The sha256 and 256-bit phash of each file, named by its path relative to `out_root` ('/' separated).
std::vector<hash::RenderedHash> hash_rendered(const std::vector<std::filesystem::path>& files,
                                              const std::filesystem::path& out_root);

}  // namespace cardan::app
