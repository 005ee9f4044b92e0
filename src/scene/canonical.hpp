// The canonical form of a resolved scene: every value after defaults and --set, one
// "key = value" line each in a fixed order, numbers in their shortest exact form. Its SHA-256 is
// the scene's fingerprint, which every file cardan writes records (io/provenance.hpp): two runs
// with the same fingerprint computed from the same scene, whatever file or --set it came from.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "io/provenance.hpp"
#include "scene/spec.hpp"

namespace cardan {

// The lines; the file path and the --set arguments are not part of them (their effect is).
std::vector<std::string> canonical_lines(const SceneSpec& scene);

// Whether a canonical line decides the cells of the scene's [scan]: the model, the start, the
// integrator and the [scan] itself (not the outputs, the camera, the map or the sweep).
bool decides_scan(std::string_view line);
// Those lines of the scene; their fingerprint is a scan file's `scan.fingerprint`, which a
// scanmap drawing the file checks (a figure's own keys do not make its scan stale).
std::vector<std::string> scan_lines(const SceneSpec& scene);

// SHA-256 (hex) of the lines, each followed by '\n'.
std::string fingerprint(const std::vector<std::string>& lines);

// Version, scene file, fingerprint and resolved lines of a scene, for the files it makes.
io::Provenance scene_provenance(const SceneSpec& scene);

}  // namespace cardan
