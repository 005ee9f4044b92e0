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

#include <toml++/toml.h>

#include "hash/imagehash.hpp"

namespace cardan::hash {
namespace {

// "file:line: key: what".
[[noreturn]] void fail_at(const std::filesystem::path& file, const toml::node* node, const std::string& key,
                          const std::string& what) {
  std::string where = file.string();
  if (node && node->source().begin.line > 0) where += ":" + std::to_string(node->source().begin.line);
  throw std::runtime_error(where + ": " + key + ": " + what);
}

bool is_hex(std::string_view s, std::size_t n) {
  return s.size() == n && std::all_of(s.begin(), s.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

std::string string_key(const std::filesystem::path& file, const toml::table& t, const std::string& key,
                       const std::string& where, bool required) {
  const toml::node* n = t.get(key);
  if (!n) {
    if (required) fail_at(file, &t, where + key, "missing");
    return "";
  }
  if (!n->is_string()) fail_at(file, n, where + key, "must be a string");
  return std::string(*n->value<std::string>());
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
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open the hash library");
  std::stringstream text;
  text << in.rdbuf();
  toml::table root;
  try {
    root = toml::parse(text.str(), path.string());
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(path.string() + ":" + std::to_string(e.source().begin.line) + ": " +
                             std::string(e.description()));
  }
  Library lib;
  for (const auto& [k, v] : root) {
    if (k != "stack" && k != "output") fail_at(path, &v, std::string(k.str()), "unknown key (expected stack, output)");
  }
  if (const toml::node* s = root.get("stack")) {
    const toml::table* t = s->as_table();
    if (!t) fail_at(path, s, "stack", "must be a table");
    lib.stack.mesa = string_key(path, *t, "mesa", "stack.", false);
    lib.stack.llvm = string_key(path, *t, "llvm", "stack.", false);
    lib.stack.renderer = string_key(path, *t, "renderer", "stack.", false);
    lib.stack.cpu = string_key(path, *t, "cpu", "stack.", false);
    lib.stack.backend = string_key(path, *t, "backend", "stack.", false);
  }
  if (const toml::node* o = root.get("output")) {
    const toml::array* outs = o->as_array();
    if (!outs) fail_at(path, o, "output", "must be an array of tables ([[output]])");
    for (std::size_t i = 0; i < outs->size(); ++i) {
      const std::string where = "output[" + std::to_string(i) + "].";
      const toml::table* t = (*outs)[i].as_table();
      if (!t) fail_at(path, &(*outs)[i], "output[" + std::to_string(i) + "]", "must be a table");
      LibraryEntry e;
      e.file = string_key(path, *t, "file", where, true);
      if (e.file.empty()) fail_at(path, t, where + "file", "must not be empty");
      const toml::node* acc = t->get("accepted");
      if (!acc || !acc->is_array()) fail_at(path, acc ? acc : t, where + "accepted", "missing or not an array");
      const toml::array& list = *acc->as_array();
      if (list.empty()) fail_at(path, acc, where + "accepted", "lists no baseline");
      for (std::size_t j = 0; j < list.size(); ++j) {
        const std::string w = where + "accepted[" + std::to_string(j) + "].";
        const toml::table* a = list[j].as_table();
        if (!a) fail_at(path, &list[j], w, "must be a table { sha256 = ..., phash = ... }");
        Accepted b;
        b.sha256 = string_key(path, *a, "sha256", w, true);
        b.phash = string_key(path, *a, "phash", w, true);
        b.stack = string_key(path, *a, "stack", w, false);
        if (!is_hex(b.sha256, 64)) fail_at(path, a->get("sha256"), w + "sha256", "must be 64 lower-case hex digits");
        if (!is_hex(b.phash, 64)) fail_at(path, a->get("phash"), w + "phash", "must be 64 lower-case hex digits (256 bits)");
        e.accepted.push_back(std::move(b));
      }
      if (lib.find(e.file)) fail_at(path, t, where + "file", "\"" + e.file + "\" is listed twice");
      auto pos = std::lower_bound(lib.entries.begin(), lib.entries.end(), e.file,
                                  [](const LibraryEntry& x, const std::string& f) { return x.file < f; });
      lib.entries.insert(pos, std::move(e));
    }
  }
  return lib;
}

std::string library_text(const Library& library) {
  std::string s;
  s += "# cardan hash library: the accepted pixel hashes of a scene's outputs.\n";
  s += "# Written by `cardan render SCENE --write-hashes PATH` (--add-hashes adds an alternate baseline);\n";
  s += "# checked by `cardan check SCENE --hashes PATH`. sha256: of the RGBA8 pixels; phash: imagehash, 256 bits.\n\n";
  s += "[stack]\n";
  s += "mesa = " + toml_string(library.stack.mesa) + "\n";
  s += "llvm = " + toml_string(library.stack.llvm) + "\n";
  s += "renderer = " + toml_string(library.stack.renderer) + "\n";
  s += "cpu = " + toml_string(library.stack.cpu) + "\n";
  // Libraries written before the backend was recorded keep their bytes.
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
  const std::string text = library_text(library);
  if (path.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec) throw std::runtime_error(path.parent_path().string() + ": cannot create the folder: " + ec.message());
  }
  const std::filesystem::path temp = path.string() + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path.string() + ": cannot write the hash library (cannot create " +
                                       temp.filename().string() + ")");
    out << text;
    out.flush();
    if (!out) {
      out.close();
      std::error_code ec;
      std::filesystem::remove(temp, ec);
      throw std::runtime_error(path.string() + ": writing the hash library failed (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    std::filesystem::remove(temp, ec);
    throw std::runtime_error(path.string() + ": cannot rename the hash library into place");
  }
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
  const int x0 = 2 * (w + gap);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool in_f = x < fresh.width && y < fresh.height, in_b = x < base.width && y < base.height;
      std::uint8_t px[4] = {255, 0, 255, 255};
      if (in_f && in_b) {
        const std::uint8_t *a = at(fresh, x, y), *b = at(base, x, y);
        int d = 0;
        for (int c = 0; c < 4; ++c) d = std::max(d, std::abs(int(a[c]) - int(b[c])));
        if (d == 0) {
          const int luma = (b[0] * 19595 + b[1] * 38470 + b[2] * 7471 + 0x8000) >> 16;
          px[0] = px[1] = px[2] = std::uint8_t(luma / 4);
        } else {
          px[0] = std::uint8_t(std::min(255, 96 + 8 * d));
          px[1] = px[2] = 0;
        }
      } else if (!in_f && !in_b) {
        px[0] = px[1] = px[2] = 128;
      }
      put(x0 + x, y, px);
    }
  return out;
}

}  // namespace cardan::hash
