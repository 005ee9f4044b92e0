// Colours and grid shapes for figures.
#include "plot/figure.hpp"

#include <algorithm>
#include <cctype>
#include <cctype>
#include <cmath>
#include <stdexcept>

namespace cardan::plot {

namespace {

struct NamedColor {
  const char* name;
  unsigned rgb;
};

// Okabe-Ito (colour-blind safe) plus plain names.
constexpr NamedColor kNamed[] = {
    {"black", 0x000000},  {"white", 0xFFFFFF},   {"gray", 0x808080},    {"grey", 0x808080},
    {"blue", 0x0072B2},   {"orange", 0xE69F00},  {"green", 0x009E73},   {"red", 0xD55E00},
    {"sky", 0x56B4E9},    {"purple", 0xCC79A7},  {"yellow", 0xF0E442},  {"vermillion", 0xD55E00},
};

constexpr unsigned kCycle[] = {0x000000, 0x0072B2, 0xD55E00, 0x009E73, 0xE69F00, 0x56B4E9, 0xCC79A7, 0xF0E442};

Color from_rgb(unsigned rgb, float a = 1) {
  return {((rgb >> 16) & 0xFF) / 255.0f, ((rgb >> 8) & 0xFF) / 255.0f, (rgb & 0xFF) / 255.0f, a};
}

}  // namespace

Color parse_color(const std::string& text) {
  for (const auto& c : kNamed)
    if (text == c.name) return from_rgb(c.rgb);
  if (!text.empty() && text[0] == '#' && (text.size() == 7 || text.size() == 9) &&
      std::all_of(text.begin() + 1, text.end(), [](char ch) { return std::isxdigit(static_cast<unsigned char>(ch)); })) {
    unsigned v = static_cast<unsigned>(std::stoul(text.substr(1, 6), nullptr, 16));
    float a = text.size() == 9 ? static_cast<float>(std::stoul(text.substr(7, 2), nullptr, 16)) / 255.0f : 1.0f;
    return from_rgb(v, a);
  }
  std::string names;
  for (const auto& c : kNamed) names += std::string(names.empty() ? "" : ", ") + c.name;
  throw std::invalid_argument("colour \"" + text + "\" is not #rrggbb, #rrggbbaa or one of " + names);
}

Color cycle_color(std::size_t index) { return from_rgb(kCycle[index % std::size(kCycle)]); }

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
