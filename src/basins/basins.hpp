// Attractors and basins over a plane of starts: the cells of a scene's [scan], whose two keys must
// both be initial.* keys (a start's angle or rate; the model is the same in every cell), each
// followed on the strobe map until it settles (settle.hpp), then identified one by one in cell
// order against the attractors found so far (catalogue.hpp). Optionally, random starts drawn
// uniformly from the scan's rectangle (a Monte Carlo estimate of the same fractions), pairs of
// nearby random starts for the uncertainty exponent of the basin boundaries (uncertainty.hpp),
// and each attractor followed again from its representative point (a confirmation).
//
// Fraction of attractor a over N starts: S = (starts that reached a) / N, with the standard
// error sqrt(S (1 - S) / N) of a binomial proportion (the grid's cells are treated as a sample).
//
// The starts are settled on worker threads, several at once in vector lanes (integrate/ensemble.hpp:
// each chunk of a start's strobe map is integrated bit for bit as it is alone), each independently
// of the others; the identification is serial in start order: the grid's cells, the random starts,
// then the pairs. So the result is the same for any thread count and lane width.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "basins/catalogue.hpp"
#include "basins/settle.hpp"
#include "basins/uncertainty.hpp"
#include "scene/spec.hpp"

namespace cardan::basins {

struct BasinSettings {
  SettleSettings settle;
  double match_tol = 1e-3;          // periodic orbits: points this close are the same orbit
  std::int64_t confirm_periods = 0; // > 0: follow each attractor again for this many periods
  std::int64_t monte_carlo = 0;     // random starts besides the grid
  std::uint64_t seed = 1;           // of the random starts and the pairs (mt19937_64)
  std::optional<UncertaintySettings> uncertainty;   // set: measure the uncertainty exponent
};

struct BasinOptions {
  int threads = 0;                  // workers (0: balanced_workers over all cores)
  std::function<void(std::size_t done, std::size_t total)> progress;  // serialised
  int lanes = 0;                    // starts per worker at once (0: ensemble_lanes(), CARDAN_LANES)
  // The grid's cells settled already, in cell order (a merge of shards, shard_file.hpp): they are
  // identified as they are instead of being settled again.
  const std::vector<Settled>* settled_cells = nullptr;
};

// A start: its two axis values and where it went.
struct Start {
  double x = 0, y = 0;
  int label = -1;                   // attractor id
  std::int64_t periods = 0;         // strobe periods it was followed
};

struct BasinResult {
  std::vector<Attractor> attractors;
  std::size_t nx = 0, ny = 0;
  std::vector<Start> cells;         // c = iy * nx + ix
  std::vector<Start> samples;       // Monte Carlo, in draw order
  std::vector<std::size_t> cell_counts, sample_counts;  // per attractor id
  std::vector<Confirmation> confirmations;               // per attractor id, when asked
  std::optional<UncertaintyResult> uncertainty;           // when asked
  std::int64_t evaluations = 0;     // right-hand side, with tangents, over every start and refinement
};

// S and sqrt(S (1 - S) / N) for `count` of `total`.
std::array<double, 2> fraction_of(std::size_t count, std::size_t total);

// Throws std::invalid_argument unless the scene has a [scan] of two initial.* keys and a drive.
void check_basin_scene(const SceneSpec& scene);

// The attractors over the scene's [scan] plane. Throws std::runtime_error naming the first start
// (in order) that met numerical trouble.
BasinResult find_attractors(const SceneSpec& scene, const BasinSettings& settings, const BasinOptions& options = {});

// Settles each start (axis values of the scene's [scan] keys) on `threads` workers of
// `lanes` lanes (basins.cpp says how), the result in start order. Throws std::runtime_error naming
// the first start (in order) that met numerical trouble, std::invalid_argument for a lane width
// this CPU cannot run.
std::vector<Settled> settle_starts(const SceneSpec& scene, const StrobeMap& map, const StateMetric& metric,
                                   const std::vector<std::array<double, 2>>& starts, const SettleSettings& settings,
                                   const BasinOptions& options = {}, std::size_t progress_offset = 0,
                                   std::size_t progress_total = 0);

}  // namespace cardan::basins
