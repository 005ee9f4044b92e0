// Hash libraries (library.hpp): TOML in with toml++, TOML out with a fixed hand-written layout so
// that the bytes depend only on the content, and the comparison and difference image of a check.
#include "hash/library.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "io/atomic_file.hpp"
#include "scene/table_reader.hpp"

#include "hash/compare.hpp"
#include "hash/imagehash.hpp"

namespace cardan::hash {

Library read_library(const TomlDocument& doc);

namespace {

bool is_hex(std::string_view s, std::size_t n) {
  return s.size() == n && std::all_of(s.begin(), s.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

// A TOML basic string literal.
std::string toml_string(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// The first capture of `re` in `s`, or "".
std::string first_match(std::string_view s, const char* re) {
  std::match_results<std::string_view::const_iterator> m;
  if (std::regex_search(s.begin(), s.end(), m, std::regex(re)) && m.size() > 1) return m[1].str();
  return "";
}

}  // namespace

std::string RenderStack::label() const {
  std::string s;
  if (!mesa.empty()) s += "Mesa " + mesa + ", ";
  s += renderer.empty() ? "unknown renderer" : renderer;
  s += ", " + (cpu.empty() ? std::string("unknown CPU") : cpu);
  if (!backend.empty()) s += ", " + backend;
  return s;
}

RenderStack parse_render_stack(std::string_view gl_renderer, std::string_view gl_version, std::string_view cpuinfo) {
  RenderStack st;
  st.renderer = std::string(gl_renderer);
  st.mesa = first_match(gl_version, R"(Mesa ([0-9][0-9A-Za-z.\-]*))");
  st.llvm = first_match(gl_renderer, R"(LLVM ([0-9][0-9.]*))");
  // llvmpipe's code depends on the SIMD width; the model name is kept for the reader.
  const std::string model = first_match(cpuinfo, R"(model name\s*:\s*([^\n]*[^\s]))");
  const std::string flags = " " + first_match(cpuinfo, R"(\nflags\s*:\s*([^\n]*))") + " ";
  const auto has = [&](const char* f) { return flags.find(std::string(" ") + f + " ") != std::string::npos; };
  std::string simd;
  if (has("avx512f")) simd = "avx512";
  else if (has("avx2")) simd = "avx2";
  else if (has("avx")) simd = "avx";
  else if (has("sse4_2")) simd = "sse4.2";
  else if (flags.size() > 2) simd = "sse2";
#if defined(__x86_64__)
  std::string arch = "x86_64";
#elif defined(__aarch64__)
  std::string arch = "aarch64";
#else
  std::string arch = "other";
#endif
  if (model.empty() && simd.empty()) {
    st.cpu = arch;
  } else {
    st.cpu = arch + (simd.empty() ? "" : " " + simd) + (model.empty() ? "" : " (" + model + ")");
  }
  return st;
}

std::string cpu_class_of_this_machine() {
  std::ifstream in("/proc/cpuinfo");
  if (!in) return "unknown";
  // The first processor's block is enough (all cores of a machine report the same flags).
  std::string text, line;
  while (std::getline(in, line)) {
    if (line.empty() && !text.empty()) break;
    text += "\n" + line;
  }
  return parse_render_stack("", "", text).cpu;
}

const LibraryEntry* Library::find(std::string_view file) const {
  auto it = std::lower_bound(entries.begin(), entries.end(), file,
                             [](const LibraryEntry& e, std::string_view f) { return e.file < f; });
  return it != entries.end() && it->file == file ? &*it : nullptr;
}

Library load_library(const std::filesystem::path& path) {
  return read_library(TomlDocument::parse_file(path));
}

Library parse_library(std::string_view text, const std::string& name) {
  return read_library(TomlDocument::parse_text(text, name));
}

Library read_library(const TomlDocument& doc) {
  TableReader root = doc.root();
  Library lib;
  if (auto t = root.table("provenance")) {
    lib.provenance.version = t->string("cardan", "");
    lib.provenance.scene = t->string("scene", "");
    lib.provenance.fingerprint = t->string("fingerprint", "");
    t->finish();
  }
  if (auto t = root.table("stack")) {
    lib.stack.mesa = t->string("mesa", "");
    lib.stack.llvm = t->string("llvm", "");
    lib.stack.renderer = t->string("renderer", "");
    lib.stack.cpu = t->string("cpu", "");
    lib.stack.backend = t->string("backend", "");
    t->finish();
  }
  if (root.type("output") != ValueType::none && root.type("output") != ValueType::array)
    root.fail("output", "must be an array of tables ([[output]])");
  for (auto& t : root.tables("output")) {
    LibraryEntry e;
    e.file = t.required_string("file");
    if (e.file.empty()) t.fail("file", "must not be empty");
    if (t.type("accepted") != ValueType::array) t.fail("accepted", "missing or not an array");
    auto list = t.tables("accepted");
    if (list.empty()) t.fail("accepted", "lists no baseline");
    for (auto& a : list) {
      Accepted b;
      b.sha256 = a.required_string("sha256");
      b.phash = a.required_string("phash");
      b.stack = a.string("stack", "");
      if (!is_hex(b.sha256, 64)) a.fail("sha256", "must be 64 lower-case hex digits");
      if (!is_hex(b.phash, 64)) a.fail("phash", "must be 64 lower-case hex digits (256 bits)");
      a.finish();
      e.accepted.push_back(std::move(b));
    }
    if (lib.find(e.file)) t.fail("file", "\"" + e.file + "\" is listed twice");
    t.finish();
    auto pos = std::lower_bound(lib.entries.begin(), lib.entries.end(), e.file,
                                [](const LibraryEntry& x, const std::string& f) { return x.file < f; });
    lib.entries.insert(pos, std::move(e));
  }
  root.finish();
  return lib;
}

std::string library_text(const Library& library) {
  std::string s;
  s += "# cardan hash library: the accepted pixel hashes of a scene's outputs.\n";
  s += "# Written by `cardan render SCENE --write-hashes PATH` (--add-hashes adds an alternate baseline);\n";
  s += "# checked by `cardan check SCENE --hashes PATH`. sha256: of the RGBA8 pixels; phash: imagehash, 256 bits.\n\n";
  if (!library.provenance.version.empty()) {
    s += "[provenance]                              # what wrote these baselines\n";
    s += "cardan = " + toml_string(library.provenance.version) + "\n";
    s += "scene = " + toml_string(library.provenance.scene) + "\n";
    s += "fingerprint = " + toml_string(library.provenance.fingerprint) + "\n\n";
  }
  s += "[stack]\n";
  s += "mesa = " + toml_string(library.stack.mesa) + "\n";
  s += "llvm = " + toml_string(library.stack.llvm) + "\n";
  s += "renderer = " + toml_string(library.stack.renderer) + "\n";
  s += "cpu = " + toml_string(library.stack.cpu) + "\n";
  if (!library.stack.backend.empty()) s += "backend = " + toml_string(library.stack.backend) + "\n";
  std::vector<const LibraryEntry*> sorted;
  for (const LibraryEntry& e : library.entries) sorted.push_back(&e);
  std::sort(sorted.begin(), sorted.end(), [](auto* a, auto* b) { return a->file < b->file; });
  for (const LibraryEntry* e : sorted) {
    s += "\n[[output]]\nfile = " + toml_string(e->file) + "\naccepted = [\n";
    for (const Accepted& a : e->accepted)
      s += "  { sha256 = " + toml_string(a.sha256) + ", phash = " + toml_string(a.phash) + ", stack = " + toml_string(a.stack) +
           " },\n";
    s += "]\n";
  }
  return s;
}

void save_library(const std::filesystem::path& path, const Library& library) {
  io::AtomicFile file(path);
  file.stream() << library_text(library);
  file.commit();
}

void add_baseline(Library& library, const RenderedHash& h, const std::string& stack_label) {
  auto pos = std::lower_bound(library.entries.begin(), library.entries.end(), h.file,
                              [](const LibraryEntry& x, const std::string& f) { return x.file < f; });
  if (pos == library.entries.end() || pos->file != h.file) pos = library.entries.insert(pos, LibraryEntry{h.file, {}});
  for (const Accepted& a : pos->accepted)
    if (a.sha256 == h.sha256) return;
  pos->accepted.push_back({h.sha256, h.phash, stack_label});
}

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::pass: return "pass";
    case Verdict::near: return "near";
    case Verdict::fail: return "FAIL";
    case Verdict::unlisted: return "UNLISTED";
    case Verdict::missing: return "MISSING";
  }
  return "?";
}

Comparison compare_hash(const LibraryEntry* entry, const RenderedHash& h, int tolerance) {
  Comparison c;
  c.file = h.file;
  if (!entry) {
    c.verdict = Verdict::unlisted;
    return c;
  }
  for (std::size_t i = 0; i < entry->accepted.size(); ++i) {
    const Accepted& a = entry->accepted[i];
    if (a.sha256 == h.sha256) {
      c.verdict = Verdict::pass;
      c.distance = 0;
      c.closest = i;
      return c;
    }
    const int d = hamming_distance(a.phash, h.phash);
    if (c.distance < 0 || d < c.distance) {
      c.distance = d;
      c.closest = i;
    }
  }
  c.verdict = c.distance >= 0 && c.distance <= tolerance ? Verdict::near : Verdict::fail;
  return c;
}

std::vector<Comparison> compare_library(const Library& library, const std::vector<RenderedHash>& rendered,
                                        int tolerance) {
  std::vector<Comparison> out;
  std::vector<std::string> seen;
  for (const RenderedHash& h : rendered) {
    out.push_back(compare_hash(library.find(h.file), h, tolerance));
    seen.push_back(h.file);
  }
  std::sort(seen.begin(), seen.end());
  for (const LibraryEntry& e : library.entries)
    if (!std::binary_search(seen.begin(), seen.end(), e.file)) out.push_back({e.file, Verdict::missing, -1, 0});
  return out;
}

image::Rgba8 side_by_side(const image::Rgba8& fresh, const image::Rgba8* baseline) {
  if (!baseline) return fresh;
  constexpr int gap = 4;
  const image::Rgba8& base = *baseline;
  const int w = std::max(fresh.width, base.width), h = std::max(fresh.height, base.height);
  image::Rgba8 out;
  out.width = 3 * w + 2 * gap;
  out.height = h;
  out.pixels.assign(std::size_t(out.width) * out.height * 4, 0);
  for (std::size_t i = 0; i < out.pixels.size(); i += 4) {
    out.pixels[i] = out.pixels[i + 1] = out.pixels[i + 2] = 128;
    out.pixels[i + 3] = 255;
  }
  const auto put = [&](int x, int y, const std::uint8_t* rgba) {
    std::copy(rgba, rgba + 4, out.pixels.data() + (std::size_t(y) * out.width + x) * 4);
  };
  const auto at = [](const image::Rgba8& im, int x, int y) {
    return im.pixels.data() + (std::size_t(y) * im.width + x) * 4;
  };
  for (int y = 0; y < fresh.height; ++y)
    for (int x = 0; x < fresh.width; ++x) put(x, y, at(fresh, x, y));
  for (int y = 0; y < base.height; ++y)
    for (int x = 0; x < base.width; ++x) put(w + gap + x, y, at(base, x, y));
  const image::Rgba8 diff = difference_image(fresh, base);
  for (int y = 0; y < diff.height; ++y)
    for (int x = 0; x < diff.width; ++x) put(2 * (w + gap) + x, y, at(diff, x, y));
  return out;
}

}  // namespace cardan::hash
