// libFuzzer target for the scene loader: any text given to cardan::parse_scene either yields a
// SceneSpec or throws SceneError with a message naming where; any other exception, a crash, a
// hang or a leak is a bug. Seed corpus: scenes/**/*.toml (.ci/hardening copies them).
//   cardan_fuzz_scene -max_total_time=60 -rss_limit_mb=2048 CORPUS_DIR
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string_view>

#include "scene/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const cardan::SceneSpec spec = cardan::parse_scene(text, "fuzz.toml");
    (void)spec;
  } catch (const cardan::SceneError& e) {
    // A rejection must say what is wrong and where.
    if (e.message.empty() || e.file != "fuzz.toml") {
      std::fprintf(stderr, "unclear SceneError: file '%s', message '%s'\n", e.file.c_str(), e.what());
      std::abort();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "parse_scene threw something other than SceneError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
