// libFuzzer targets for the readers of files cardan wrote and reads back: sweep and scan shards (merge),
// hash libraries, and provenance records (CSV comment lines, JSON). Any input either reads or is
// refused with an error naming the input; another exception, a crash, a hang or a leak is a bug.
// One source, three targets (CARDAN_FUZZ_TARGET picks the reader); inputs are read from memory.
// Seeds: tests/fuzz/seeds/<target>/ (.ci/hardening passes them).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "hash/library.hpp"
#include "io/provenance.hpp"
#include "output/merge.hpp"
#include "scene/error.hpp"

namespace {

[[noreturn]] void unclear(const char* what, const std::string& message) {
  std::fprintf(stderr, "%s: unclear rejection: %s\n", what, message.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
#if CARDAN_FUZZ_TARGET == 1
  std::istringstream in(text);
  try {
    cardan::output::check_part(in, "part.csv");
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).rfind("merge: part.csv", 0) != 0) unclear("merge", e.what());
  }
#elif CARDAN_FUZZ_TARGET == 2
  try {
    const cardan::hash::Library l = cardan::hash::parse_library(text, "input.hashes");
    (void)cardan::hash::library_text(l);
  } catch (const cardan::SceneError& e) {
    if (e.message.empty() || e.file != "input.hashes") unclear("library", e.what());
  }
#else
  std::istringstream in(text);
  if (auto p = cardan::io::read_csv_provenance(in)) (void)cardan::io::csv_comment_lines(*p);
  try {
    if (auto p = cardan::io::json_text_provenance(text, "input.json")) (void)cardan::io::to_json(*p);
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).rfind("input.json: ", 0) != 0) unclear("json provenance", e.what());
  }
#endif
  return 0;
}
