// The GLSL files of shaders/, embedded into the binary at build time (cmake/embed_shaders.cmake)
// so cardan runs from any folder. Every shaders/*.glsl is embedded; a shader is looked up by its
// file name with or without the ".glsl" suffix: source("mesh.vert") == source("mesh.vert.glsl").
#pragma once

#include <string_view>
#include <vector>

namespace cardan::shaders {

// The text of an embedded shader; throws std::invalid_argument listing the known names.
std::string_view source(std::string_view name);

// The names of all embedded shaders (file names without ".glsl"), sorted.
std::vector<std::string_view> names();

}  // namespace cardan::shaders
