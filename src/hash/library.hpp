// Hash libraries: the accepted pixel hashes of a scene's rendered outputs, for regression checks
// across machines (`cardan render --write-hashes`, `cardan check`).
//
// A library is a TOML file (the scenes are TOML and toml++ is already in the stack; comments are
// allowed and every accepted baseline is one line, so a re-bless shows as a small line diff):
//
//   [stack]                                   # who wrote the newest baseline
//   mesa = "22.3.6"
//   llvm = "15.0.6"
//   renderer = "llvmpipe (LLVM 15.0.6, 256 bits)"
//   cpu = "x86_64 avx2 (Intel(R) Xeon(R) ...)"
//   backend = "egl-surfaceless"                # the GL context's backend; left out when unknown
//
//   [[output]]
//   file = "double/swing/frame_000000.png"   # relative to the render's --out folder
//   accepted = [
//     { sha256 = "<64 hex>", phash = "<64 hex>", stack = "Mesa 22.3.6, llvmpipe (...), x86_64 avx2" },
//   ]
//
// sha256 is of the decoded RGBA8 pixels (hash_file.hpp), phash the 256-bit imagehash phash
// (hash_size 16). An output passes when its sha256 is one of the accepted ones; otherwise it is
// "near" when its phash is within `tolerance` bits of an accepted phash, else it fails.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "image/png.hpp"
#include "io/provenance.hpp"

namespace cardan::hash {

// What the pixels of a render depend on besides the scene.
struct RenderStack {
  std::string mesa;       // Mesa version from GL_VERSION ("" when not Mesa)
  std::string llvm;       // LLVM version from GL_RENDERER ("" when not shown)
  std::string renderer;   // GL_RENDERER
  std::string cpu;        // "<arch> <widest SIMD> (<model name>)" from /proc/cpuinfo
  std::string backend;    // gl::ContextInfo::backend ("egl-surfaceless", "osmesa", ...); "" when unknown
  // One line for an accepted baseline's `stack` field.
  std::string label() const;
};

// The stack from GL_RENDERER, GL_VERSION and the text of /proc/cpuinfo (the backend left empty).
RenderStack parse_render_stack(std::string_view gl_renderer, std::string_view gl_version, std::string_view cpuinfo);

// The CPU part of parse_render_stack for this machine (reads /proc/cpuinfo; "unknown" if absent).
std::string cpu_class_of_this_machine();

struct Accepted {
  std::string sha256;     // 64 hex digits
  std::string phash;      // 64 hex digits (256 bits)
  std::string stack;      // RenderStack::label() of the run that produced it
};

struct LibraryEntry {
  std::string file;                 // relative path, '/' separated
  std::vector<Accepted> accepted;   // alternate baselines, oldest first
};

struct Library {
  io::Provenance provenance;        // the cardan version and scene of the newest baseline
  RenderStack stack;                // of the newest baseline
  std::vector<LibraryEntry> entries;  // sorted by file
  // The entry of `file`, or nullptr.
  const LibraryEntry* find(std::string_view file) const;
};

// Reads a library; throws std::runtime_error naming the file, line and key on bad content.
Library load_library(const std::filesystem::path& path);
// The same for a library's text; `name` names it in errors.
Library parse_library(std::string_view text, const std::string& name);

// The library as TOML text (entries sorted by file, fixed formatting: same library, same bytes).
std::string library_text(const Library& library);

// Writes library_text to `path` through a temporary name renamed when complete.
void save_library(const std::filesystem::path& path, const Library& library);

// One rendered file's hashes.
struct RenderedHash {
  std::string file;       // relative path, as in the library
  std::string sha256;
  std::string phash;      // 256-bit
};

// Adds `h` as an accepted baseline of its file (a new entry when the file is new) unless its
// sha256 is accepted already. Keeps entries sorted.
void add_baseline(Library& library, const RenderedHash& h, const std::string& stack_label);

enum class Verdict {
  pass,       // sha256 accepted
  near,       // phash within the tolerance of an accepted phash
  fail,       // neither
  unlisted,   // rendered but not in the library
  missing,    // in the library but not rendered
};

// "pass", "near", "FAIL", "UNLISTED", "MISSING".
const char* verdict_name(Verdict v);

struct Comparison {
  std::string file;
  Verdict verdict = Verdict::fail;
  int distance = -1;        // smallest phash distance to an accepted baseline (-1: none compared)
  std::size_t closest = 0;  // index of that baseline in the entry's accepted list
};

// Compares one rendered file with its entry (nullptr: not in the library).
Comparison compare_hash(const LibraryEntry* entry, const RenderedHash& h, int tolerance);

// Compares every rendered file, then lists library entries that were not rendered as missing.
// Results follow `rendered`'s order, then the missing ones in library order.
std::vector<Comparison> compare_library(const Library& library, const std::vector<RenderedHash>& rendered,
                                        int tolerance);

// New | baseline | difference side by side on one canvas (4-pixel grey gaps). The difference panel
// is difference_image (compare.hpp): the baseline dimmed to a quarter where the pixels are equal
// and red, brighter with the largest channel difference, where they differ; parts covered by only
// one image are magenta. Without a baseline (nullptr) the canvas is the new image alone.
image::Rgba8 side_by_side(const image::Rgba8& fresh, const image::Rgba8* baseline);

}  // namespace cardan::hash
