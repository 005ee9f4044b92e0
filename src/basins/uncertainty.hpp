// The uncertainty exponent of the basin boundaries over the plane of starts (Grebogi, McDonald,
// Ott and Yorke 1983; McDonald, Grebogi, Ott and Yorke 1985), docs/basins.md, "Uncertainty exponent".
//
// A start x drawn uniformly from the scan's rectangle is epsilon-uncertain when x and its twin
// x + epsilon e reach different attractors; e is a random unit direction in the plane in units
// where each axis spans 1 (the twin is x + epsilon (cos a (x_max - x_min), sin a (y_max - y_min))).
// The fraction f(epsilon) of uncertain starts scales as epsilon^alpha: alpha = 1 for a smooth
// boundary, alpha < 1 for a fractal one of box-counting dimension D = 2 - alpha.
//
// The pairs are settled with the grid (basins.hpp) and identified through its catalogue, so their
// attractor ids agree with the grid's; this file draws them and turns their labels into f and alpha.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scene/spec.hpp"

namespace cardan::basins {

struct UncertaintySettings {
  std::vector<double> epsilons;     // each in (0, 1), distinct
  std::int64_t pairs = 400;         // pairs drawn per epsilon
};

// 1e-1 .. 1e-4, six values evenly spaced in log epsilon.
std::vector<double> default_epsilons();

// How the twin of a start is placed (the JSON's "direction").
inline constexpr std::string_view uncertainty_direction =
    "x + epsilon e, e a random unit vector in the plane with each axis scaled to its range: "
    "dx = epsilon cos(a) (x_max - x_min), dy = epsilon sin(a) (y_max - y_min), a uniform";

// Throws std::invalid_argument naming --epsilons or --uncertainty-starts when out of range.
void check_uncertainty(const UncertaintySettings& s);
// Throws std::invalid_argument unless both scan axes span a range (more than one distinct value).
void check_uncertainty_scan(const SceneSpec& scene);

// The starts, from mt19937_64 seeded with seed_seq{seed mod 2^32, seed / 2^32, 0x756e63 ("unc")}
// (a stream of its own, not the Monte Carlo samples'): for epsilon i and pair j, start 2 (i N + j) and its twin 2 (i N + j) + 1.
// A start is uniform in the scan's rectangle; its twin may lie up to epsilon outside it.
std::vector<std::array<double, 2>> uncertainty_starts(const ScanSpec& scan, const UncertaintySettings& s,
                                                      std::uint64_t seed);

// The straight line y = a + b x fitted by least squares to (x_i, y_i): b, and its standard error
// from the residuals, sqrt(sum r_i^2 / (n - 2) / sum (x_i - mean x)^2) (absent for n = 2).
struct LineFit {
  std::optional<double> slope, slope_error;
};
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

struct UncertaintyResult {
  std::vector<double> epsilons;
  std::vector<std::size_t> pairs;       // drawn (N)
  std::vector<std::size_t> uncertain;   // of the pairs with both starts settled, those with two labels
  std::vector<std::size_t> excluded;    // pairs with a start that is unsettled
  std::vector<double> fraction;         // uncertain / (pairs - excluded); NaN when every pair is excluded
  std::vector<double> fraction_error;   // sqrt(f (1 - f) / (pairs - excluded)), binomial
  std::size_t fitted = 0;               // epsilons with f > 0, over which alpha is fitted
  std::optional<double> alpha, alpha_error;   // the slope of ln f against ln epsilon, and its error
  std::string message;                  // why alpha or its error is undefined; empty when both are known
  // D = 2 - alpha, when alpha is known.
  std::optional<double> dimension() const {
    return alpha ? std::optional<double>(2 - *alpha) : std::nullopt;
  }
};

// f and alpha from the attractor ids of the starts (uncertainty_starts' order); unsettled[id] says
// whether attractor id is the unsettled entry.
UncertaintyResult measure_uncertainty(const UncertaintySettings& s, const std::vector<int>& labels,
                                      const std::vector<bool>& unsettled);

}  // namespace cardan::basins
