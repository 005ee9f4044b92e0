// The simulation side of figure outputs: runs what a scene's figure outputs need (trajectory,
// strobe points, sweep) and draws them. The one entry point the `cardan render` and
// `cardan figure` commands call.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "plot/figure_output.hpp"
#include "scene/spec.hpp"

namespace cardan::gl {
class Context;
}

namespace cardan::plot {

// Computes what `needs` asks for: the trajectory at simulation.sample_dt to simulation.t_end,
// the strobe/section points of [poincare], and each [sweep] value's points (run_sweep on
// `threads` threads) and/or trajectory. Method results (workprecision) are not computed here: the
// bench fills FigureData::methods. Throws the integrator's errors, naming the sweep value.
FigureData compute_figure_data(const SceneSpec& scene, const FigureNeeds& needs, int threads);

// Every figure output of the scene (or only the one named `only`), validated first, simulated
// once for all of them, drawn to <out_root>/<scene name>/<output name>.png. Returns the files
// written. `context` may be null (a context is made for the call).
std::vector<std::filesystem::path> render_figure_outputs(const SceneSpec& scene, const std::filesystem::path& out_root,
                                                         int threads, const std::string& only = "",
                                                         gl::Context* context = nullptr);

}  // namespace cardan::plot
