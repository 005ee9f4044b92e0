// `cardan check`: renders a scene again and compares every PNG with a hash library
// (hash/library.hpp): a listed sha256 passes, a phash within --tolerance bits is "near" (a failure
// under --strict), anything else fails and leaves new | baseline | difference images to look at.
#include <stdlib.h>

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "app/commands.hpp"
#include "app/common.hpp"
#include "app/render_outputs.hpp"
#include "hash/hash_file.hpp"
#include "hash/library.hpp"
#include "image/png.hpp"
#include "scene/scene.hpp"

namespace cardan::app {

namespace {

struct CheckCommand {
  std::string scene;
  std::string hashes;
  int tolerance = 2;
  bool strict = false;
  std::string baseline;
  std::string out;
  std::string only;
  int threads = 0;
  bool quiet = false;
  std::vector<std::string> overrides;
};

// A fresh folder under $TMPDIR (or /tmp) for the renders.
std::filesystem::path make_temp_dir() {
  std::string templ = (std::filesystem::temp_directory_path() / "cardan-check-XXXXXX").string();
  if (!mkdtemp(templ.data())) throw std::runtime_error("cannot create a temporary folder " + templ);
  return templ;
}

// Writes <dir>/<file>.new.png, .baseline.png and .diff.png (new | baseline | difference) for a
// failed output; returns the difference image's path.
std::filesystem::path write_failure_images(const std::filesystem::path& dir, const std::filesystem::path& fresh_png,
                                           const std::string& file, const std::string& baseline_dir) {
  const image::Rgba8 fresh = image::read_png(fresh_png);
  std::string stem = file;
  if (stem.size() > 4 && stem.compare(stem.size() - 4, 4, ".png") == 0) stem.resize(stem.size() - 4);
  const std::filesystem::path base = dir / stem;
  std::filesystem::create_directories(base.parent_path());
  image::write_png(base.string() + ".new.png", fresh);
  image::Rgba8 old;
  bool have_old = false;
  if (!baseline_dir.empty()) {
    const std::filesystem::path old_png = std::filesystem::path(baseline_dir) / file;
    std::error_code ec;
    if (std::filesystem::exists(old_png, ec)) {
      old = image::read_png(old_png);
      have_old = true;
      image::write_png(base.string() + ".baseline.png", old);
    }
  }
  if (!have_old) return base.string() + ".new.png";
  image::write_png(base.string() + ".diff.png", hash::side_by_side(fresh, &old));
  return base.string() + ".diff.png";
}

void run_check(const CheckCommand& o) {
  const hash::Library library = hash::load_library(o.hashes);  // bad library: fail before rendering
  const SceneSpec spec = load_scene(o.scene, o.overrides);
  print_warnings(spec, o.quiet);
  const bool temp_out = o.out.empty();
  const std::filesystem::path out = temp_out ? make_temp_dir() : std::filesystem::path(o.out);
  SceneRenderOptions ro;
  ro.only = o.only;
  ro.quiet = true;
  const unsigned hw = std::thread::hardware_concurrency();
  ro.threads = o.threads > 0 ? o.threads : static_cast<int>(hw > 0 ? hw : 2);
  ro.sweep_threads = o.threads;
  ro.record_stack = true;
  const SceneRender r = render_scene_outputs(spec, out, ro);
  const std::vector<hash::RenderedHash> hashes = hash_rendered(r.files, out);
  // With --only, library entries of other outputs are not expected.
  hash::Library expected = library;
  if (!o.only.empty()) {
    const std::string dir = spec.name + "/" + o.only + "/", png = spec.name + "/" + o.only + ".png";
    std::erase_if(expected.entries, [&](const hash::LibraryEntry& e) { return e.file.rfind(dir, 0) != 0 && e.file != png; });
  }
  std::vector<hash::Comparison> results = hash::compare_library(expected, hashes, o.tolerance);

  int passed = 0, near = 0, failed = 0;
  const std::filesystem::path failures = out / "check-failures";
  std::error_code ec_clean;
  std::filesystem::remove_all(failures, ec_clean);  // images of an earlier check in the same --out
  for (std::size_t i = 0; i < results.size(); ++i) {
    const hash::Comparison& c = results[i];
    switch (c.verdict) {
      case hash::Verdict::pass: ++passed; break;
      case hash::Verdict::near:
        ++near;
        std::printf("near%s %s: phash %d bit(s) from baseline %zu (tolerance %d)\n", o.strict ? " (strict: FAIL)" : "",
                    c.file.c_str(), c.distance, c.closest + 1, o.tolerance);
        break;
      case hash::Verdict::missing:
        ++failed;
        std::printf("MISSING %s: in %s but not rendered\n", c.file.c_str(), o.hashes.c_str());
        break;
      case hash::Verdict::unlisted:
      case hash::Verdict::fail: {
        ++failed;
        const std::filesystem::path img = write_failure_images(failures, r.files[i], c.file, o.baseline);
        if (c.verdict == hash::Verdict::unlisted)
          std::printf("UNLISTED %s: rendered but not in %s (image: %s)\n", c.file.c_str(), o.hashes.c_str(),
                      img.string().c_str());
        else
          std::printf("FAIL %s: phash %d bits from the closest baseline (tolerance %d); see %s\n", c.file.c_str(),
                      c.distance, o.tolerance, img.string().c_str());
        break;
      }
    }
  }
  std::printf("check: %d passed, %d near, %d failed\n", passed, near, failed);
  const bool ok = failed == 0 && !(o.strict && near > 0);
  if (!o.quiet) {
    if (library.stack.label() != r.stack.label())
      std::fprintf(stderr, "cardan: baselines from %s; this run: %s\n", library.stack.label().c_str(),
                   r.stack.label().c_str());
    if (!ok || !temp_out) std::fprintf(stderr, "cardan: renders in %s\n", out.string().c_str());
  }
  if (temp_out && ok) {
    std::error_code ec;
    std::filesystem::remove_all(out, ec);
  }
  std::fflush(stdout);
  if (!ok) throw Exit{1};
}

}  // namespace

void add_check_command(CLI::App& app) {
  auto o = std::make_shared<CheckCommand>();
  CLI::App* cmd = app.add_subcommand("check", "Render a scene again and compare every PNG with a hash library");
  cmd->footer(
      "Each output file passes when its pixel SHA-256 is one of the library's accepted ones, is\n"
      "\"near\" when its 256-bit phash is within --tolerance bits of an accepted phash (a failure\n"
      "with --strict), and fails otherwise; files rendered but not listed, or listed but not\n"
      "rendered, fail too. For a failure, <out>/check-failures/<file>.new.png is written and, when\n"
      "--baseline holds the old images (a folder laid out like --out), .baseline.png and\n"
      ".diff.png (new | baseline | difference). Exit status 0 when all pass, else 1.\n"
      "Libraries are written by `cardan render SCENE --write-hashes PATH` (--add-hashes for an\n"
      "alternate baseline). Use the same --set overrides as when the library was written.\n"
      "Example:\n"
      "  cardan render scenes/double.toml --set 'output[0].t_end=1' --write-hashes double.toml.hashes\n"
      "  cardan check scenes/double.toml --set 'output[0].t_end=1' --hashes double.toml.hashes");
  cmd->add_option("scene", o->scene, "Scene file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--hashes", o->hashes, "Hash library (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--tolerance", o->tolerance, "phash bits that still count as near (default 2)")
      ->check(CLI::Range(0, 256));
  cmd->add_flag("--strict", o->strict, "Near is a failure: only listed SHA-256 pass");
  cmd->add_option("--baseline", o->baseline, "Folder with the baseline images (laid out like --out)");
  cmd->add_option("--out", o->out, "Folder for the new renders (default: a temporary folder, kept on failure)");
  cmd->add_option("--only", o->only, "Check only the output of this name");
  cmd->add_option("--threads", o->threads, "Threads (default: the number of cores)")->check(CLI::Range(1, 256));
  cmd->add_option("--set", o->overrides, "Override a scene value: KEY=VALUE, KEY a toml path, VALUE a TOML literal");
  cmd->add_flag("-q,--quiet", o->quiet, "Print only the failures and the summary");
  cmd->callback([o] { run_check(*o); });
}

}  // namespace cardan::app
