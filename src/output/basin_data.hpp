// The attractors of a plane of starts (basins/basins.hpp) as a basins figure draws them
// (plot::BasinData), the settings a scene's basins output asks for, and the colours of a movie's
// frames, kept for the attractors that go on from one frame to the next.
#pragma once

#include <cstddef>
#include <vector>

#include "basins/basins.hpp"
#include "basins/state_metric.hpp"
#include "plot/figure_output.hpp"
#include "scene/spec.hpp"

namespace cardan::output {

// `cardan attractors`'s defaults, with the keys the output gives.
basins::BasinSettings basin_settings(const BasinFigureSpec& keys);

// The figure's data: cell labels, a legend entry per attractor (colour slot slots[id]; slot = id
// when `slots` is empty), the periodic attractors' strobe points where the axes are state
// coordinates, and the default title.
plot::BasinData basin_data(const SceneSpec& scene, const basins::BasinResult& result,
                           const std::vector<std::size_t>& slots = {});

// Colour slots over the frames of a movie. An attractor continues one of the frame before when
// it has the same kind (chaotic and quasi-periodic count as one) and period and lies nearest to it
// within `reach` (the smallest StateMetric distance between their orbits, or samples for
// non-periodic ones); it then keeps that one's slot. The others take the smallest slot no
// attractor of this frame holds.
class SlotTracker {
 public:
  explicit SlotTracker(double reach) : reach_(reach) {}
  std::vector<std::size_t> next(const basins::BasinResult& frame, const basins::StateMetric& metric);

 private:
  struct Known {
    basins::AttractorKind kind;
    int period;
    std::vector<double> points;   // periodic: the orbit; else the representative point
    int width;
    std::size_t slot;
  };
  double reach_;
  std::vector<Known> known_;
};

}  // namespace cardan::output
