// libFuzzer targets for the readers of files cardan wrote and reads back: sweep shards (merge),
// hash libraries, and provenance records (CSV comment lines, JSON). Any input either reads or is
// refused with a std::runtime_error/SceneError naming the file; another exception, a crash, a
// hang or a leak is a bug. One source, three targets (CARDAN_FUZZ_TARGET picks the reader).
// Seeds: tests/fuzz/seeds/<target>/ (.ci/hardening passes them).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "hash/library.hpp"
#include "io/provenance.hpp"
#include "output/sweep_csv.hpp"
#include "scene/error.hpp"

namespace {

// The input as a file of its own (the readers read files), named so that messages name it.
std::filesystem::path input_file(const std::uint8_t* data, std::size_t size, const char* ext) {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() / ("cardan-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const auto p = dir / (std::string("input") + ext);
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p;
}

[[noreturn]] void unclear(const char* what, const std::string& message) {
  std::fprintf(stderr, "%s: unclear rejection: %s\n", what, message.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
#if CARDAN_FUZZ_TARGET == 1
  const auto part = input_file(data, size, ".csv");
  const auto out = part.parent_path() / "merged.csv";
  try {
    cardan::output::merge_sweep_parts(out, {part});
    // One part alone merges only when it holds every value of its sweep.
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).find("merge: ") != 0) unclear("merge", e.what());
    if (std::filesystem::exists(out)) unclear("merge", "a refused merge wrote its output");
  }
  std::filesystem::remove(out);
#elif CARDAN_FUZZ_TARGET == 2
  const auto lib = input_file(data, size, ".hashes");
  try {
    const cardan::hash::Library l = cardan::hash::load_library(lib);
    (void)cardan::hash::library_text(l);
  } catch (const cardan::SceneError& e) {
    if (e.message.empty() || e.file.find("input.hashes") == std::string::npos) unclear("library", e.what());
  }
#else
  const auto csv = input_file(data, size, ".csv");
  try {
    if (auto p = cardan::io::read_csv_provenance(csv)) (void)cardan::io::csv_comment_lines(*p);
  } catch (const std::runtime_error& e) {
    unclear("csv provenance", e.what());   // any bytes are a CSV; only an unreadable file may fail
  }
  const auto json = input_file(data, size, ".json");
  try {
    if (auto p = cardan::io::read_json_provenance(json)) (void)cardan::io::to_json(*p);
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).find("input.json") == std::string::npos) unclear("json provenance", e.what());
  }
#endif
  return 0;
}
