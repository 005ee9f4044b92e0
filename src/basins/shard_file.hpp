// The files of attractors besides `cardan attractors`'s own JSON writer: the record a run's files
// carry (attractors_provenance), that JSON read back for figures drawn from it (read_attractors),
// and shards of a plane of starts.
//
// Shards of a plane of starts: `cardan attractors --shard I/N` settles the cells c with
// c % N == I - 1 (runs::shard_values, as scans deal their cells) and writes what each reached as
// a JSON document; `cardan attractors --merge` reads every shard back and identifies all the cells
// in cell order, exactly as one run does (find_attractors with BasinOptions::settled_cells), so
// the merged result is the same bytes as the one-machine one. Identification is serial and needs
// every cell, which is why the shards carry the settled orbits, not attractor ids:
//
//   {"shard": "2/4", "cells": 1024,
//    "settled": [{"cell": 1, "kind": "periodic", "period": 1, "width": 4, "points": [...],
//                 "residual": ..., "periods": ..., "megno": ..., "exponent": ..., "evaluations": ...}, ...],
//    "provenance": {...}}
//
// Numbers are written so that they read back bit for bit (io/json.hpp; non-finite ones as the
// strings "inf", "-inf", "nan").
#pragma once

#include <cstddef>
#include <filesystem>
#include <vector>

#include "basins/basins.hpp"
#include "basins/settle.hpp"
#include "io/json.hpp"
#include "io/provenance.hpp"
#include "scene/spec.hpp"

namespace cardan::basins {

// The record of a run of `scene` with `settings`: the scene's, the command, and every setting that
// decides the result (shards add their "shard").
io::Provenance attractors_provenance(const SceneSpec& scene, const BasinSettings& settings);

// Throws naming `file` and every difference unless `theirs` records a run of `scene` with
// `settings`: the lines that decide the cells (scene/canonical.hpp: model, start, integrator,
// plane), the strobe phase, the settling options, and with `same_build` the cardan build.
void check_same_plane(const std::string& file, const io::Provenance& theirs, const SceneSpec& scene,
                      const BasinSettings& settings, bool same_build);

// `cardan attractors`'s JSON (`path`, parsed) as far as figures need it: the attractors (id, kind,
// period, point, orbit), every cell's label and the counts. Throws std::runtime_error naming the
// file unless it was made from `scene`'s model, start, integrator and plane (the lines that decide
// the cells, scene/canonical.hpp) with `settings`, naming what differs.
BasinResult read_attractors(const std::filesystem::path& path, const SceneSpec& scene, const BasinSettings& settings);

// The document of a shard: `cells` (the cell numbers, ascending) and what each settled on.
io::Json shard_document(const std::string& shard, std::size_t total_cells, const std::vector<std::size_t>& cells,
                        const std::vector<Settled>& settled);

// One shard read back: its "shard" text, the plane's cell count and its cells.
struct ShardPart {
  std::filesystem::path path;
  std::string shard;
  std::size_t total_cells = 0;
  std::vector<std::size_t> cells;
  std::vector<Settled> settled;
};

// Reads a shard's "settled" list (the caller checks its provenance), each state `width` entries
// wide; throws std::runtime_error naming the file and the entry that is malformed.
ShardPart read_shard(const std::filesystem::path& path, const io::Json& doc, int width);

// Every cell of the plane from the parts, in cell order. Throws std::runtime_error naming a part
// given twice, parts of different shard counts or planes, a cell held twice, and the shards
// missing (as "run shard 3/4").
std::vector<Settled> merge_shards(const std::vector<ShardPart>& parts);

}  // namespace cardan::basins
