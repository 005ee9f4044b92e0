// The loader's parts, shared between the files of src/scene.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "scene/scene.hpp"
#include "scene/table_reader.hpp"

namespace cardan {

// Names for scenes and outputs become file names: letters, digits, _ and - (and . if allowed).
bool is_portable_name(std::string_view s, bool allow_dot);

// `count` values from `from` to `to`, both included (the last is exactly `to`).
std::vector<double> linear_values(double from, double to, std::size_t count);

// The values of a sweep or a scan axis: values = [...], or from/to/count (both ends included).
std::vector<double> read_values(TableReader& r);

// A [camera] table (every key optional).
CameraSpec read_camera(TableReader& table);

// Every [[output]] of the scene, with the [figure] defaults; `scene` has its model, map, sweep
// and camera read already.
std::vector<OutputSpec> read_outputs(TableReader& root, const SceneSpec& scene);

// Throws std::invalid_argument (a message listing what can be swept) when `key` is not a
// numeric scene key that sweeps and scans can set (scene/parameters.hpp).
void check_parameter_key(const SceneSpec& scene, const std::string& key);

}  // namespace cardan
