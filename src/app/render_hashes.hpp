// Hash libraries of rendered files: the render stack the pixels depend on, every file's hashes,
// and copies of the files as baseline images (`render --write-hashes`, `check`).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "gl/context.hpp"
#include "hash/library.hpp"

namespace cardan::app {

// The GL and CPU the pixels came from.
hash::RenderStack render_stack(const gl::ContextInfo& gl);

// The sha256 and 256-bit phash of each file, named by its path relative to `out_root` ('/' separated).
std::vector<hash::RenderedHash> hash_rendered(const std::vector<std::filesystem::path>& files,
                                              const std::filesystem::path& out_root);

// Copies each file to <dir>/<its path relative to out_root>, the layout of a library's `file`
// entries (for `cardan check --baseline-dir`), each through a temporary name renamed when complete.
// With keep_existing, files already in `dir` are left as they are. Returns how many were copied.
std::size_t copy_baseline_images(const std::vector<std::filesystem::path>& files, const std::filesystem::path& out_root,
                                 const std::filesystem::path& dir, bool keep_existing);

}  // namespace cardan::app
