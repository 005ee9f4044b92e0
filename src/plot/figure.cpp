// Colours and grid shapes for figures.
#include "plot/figure.hpp"

#include <algorithm>
#include <cctype>
#include <cctype>
#include <cmath>
#include <stdexcept>

namespace cardan::plot {

namespace {

constexpr unsigned kCycle[] = {0x000000, 0x0072B2, 0xD55E00, 0x009E73, 0xE69F00, 0x56B4E9, 0xCC79A7, 0xF0E442};

}  // namespace

Color cycle_color(std::size_t index) { return color_from_rgb(kCycle[index % std::size(kCycle)]); }

void grid_for(int n, double aspect, int& rows, int& columns) {
  n = std::max(1, n);
  // The grid whose cells are closest to square, with few empty cells.
  double best = 1e300;
  rows = 1;
  columns = n;
  for (int c = 1; c <= n; ++c) {
    int r = (n + c - 1) / c;
    double cell_aspect = aspect * r / c;   // cell width / height
    double cost = std::fabs(std::log(cell_aspect)) + 0.3 * (r * c - n);
    if (cost < best - 1e-12) {
      best = cost;
      rows = r;
      columns = c;
    }
  }
}

}  // namespace cardan::plot
