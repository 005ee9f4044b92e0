#include "app/render_hashes.hpp"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "hash/hash_file.hpp"
#include "io/atomic_file.hpp"

namespace cardan::app {

hash::RenderStack render_stack(const gl::ContextInfo& gl) {
  hash::RenderStack stack = hash::parse_render_stack(gl.renderer, gl.version, "");
  stack.cpu = hash::cpu_class_of_this_machine();
  stack.backend = gl.backend;
  return stack;
}

std::vector<hash::RenderedHash> hash_rendered(const std::vector<std::filesystem::path>& files,
                                              const std::filesystem::path& out_root) {
  std::vector<hash::RenderedHash> out;
  for (const auto& f : files) {
    const hash::FileHashes h = hash::hash_png_file(f, 16);
    out.push_back({std::filesystem::relative(f, out_root).generic_string(), h.sha256, h.phash});
  }
  return out;
}

std::size_t copy_baseline_images(const std::vector<std::filesystem::path>& files, const std::filesystem::path& out_root,
                                 const std::filesystem::path& dir, bool keep_existing) {
  std::size_t copied = 0;
  for (const auto& f : files) {
    const std::filesystem::path to = dir / std::filesystem::relative(f, out_root);
    std::error_code ec;
    if (std::filesystem::exists(to, ec) && (keep_existing || std::filesystem::equivalent(f, to, ec))) continue;
    std::ifstream in(f, std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in && !in.eof()) throw std::runtime_error("cannot read " + f.string());
    io::write_file_atomically(to, bytes);
    ++copied;
  }
  return copied;
}

}  // namespace cardan::app
