// `cardan check`: renders a scene again and compares every PNG with a hash library
// (hash/library.hpp): a listed sha256 passes; otherwise a baseline image of --baseline-dir decides
// by the pixel tolerance (hash/compare.hpp), or without one a phash within --tolerance bits is
// "near" (a failure under --strict); failures leave new | baseline | difference images to look at,
// and --report writes all of it as one HTML page (hash/report.hpp).
#include <stdlib.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "app/commands.hpp"
#include "app/render_hashes.hpp"
#include "output/scene_outputs.hpp"
#include "hash/compare.hpp"
#include "hash/hash_file.hpp"
#include "hash/library.hpp"
#include "hash/report.hpp"
#include "image/png.hpp"
#include "io/atomic_file.hpp"
#include "scene/scene.hpp"

namespace cardan::app {

namespace {

struct CheckCommand {
  std::string scene;
  std::string hashes;
  int tolerance = 2;
  bool strict = false;
  std::string baseline_dir;
  hash::PixelTolerance pixels;
  std::string report;
  std::string renamed_baseline;  // the old --baseline, refused with a message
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

// The bytes of a file.
std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot read");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// `image` encoded as PNG bytes, through a scratch file (removed again).
std::string png_bytes(const image::Rgba8& image, const std::filesystem::path& scratch) {
  image::write_png(scratch, image);
  std::string bytes = slurp(scratch);
  std::error_code ec;
  std::filesystem::remove(scratch, ec);
  return bytes;
}

void run_check(const CheckCommand& o) {
  if (!o.renamed_baseline.empty())
    throw std::runtime_error("check: --baseline is now --baseline-dir (its images now also decide the verdict when "
                             "the SHA-256 differs: see --pixel-tolerance and --pixel-fraction)");
  const hash::Library library = hash::load_library(o.hashes);  // bad library: fail before rendering
  SceneArgs args;
  args.scene = o.scene;
  args.overrides = o.overrides;
  args.quiet = o.quiet;
  const SceneSpec spec = load(args);
  const bool temp_out = o.out.empty();
  const std::filesystem::path out = temp_out ? make_temp_dir() : std::filesystem::path(o.out);
  output::SceneRenderOptions ro;
  ro.only = o.only;
  ro.quiet = true;
  const unsigned hw = std::thread::hardware_concurrency();
  ro.threads = o.threads > 0 ? o.threads : static_cast<int>(hw > 0 ? hw : 2);
  ro.sweep_threads = o.threads;
  ro.png_only = true;   // libraries hold PNGs: no video, PDF or SVG is written to be thrown away
  const output::SceneRender r = output::render_scene(spec, out, ro);
  const hash::RenderStack stack = render_stack(r.gl);
  const std::vector<hash::RenderedHash> hashes = hash_rendered(r.files, out);
  // With --only, library entries of other outputs are not expected.
  hash::Library expected = library;
  if (!o.only.empty()) {
    const std::string dir = spec.name + "/" + o.only + "/", png = spec.name + "/" + o.only + ".png";
    std::erase_if(expected.entries, [&](const hash::LibraryEntry& e) { return e.file.rfind(dir, 0) != 0 && e.file != png; });
  }
  const std::vector<hash::Comparison> results = hash::compare_library(expected, hashes, o.tolerance);

  // The baseline image of a library file, or an empty path when there is none.
  const auto baseline_of = [&](const std::string& file) {
    std::filesystem::path p;
    std::error_code ec;
    if (!o.baseline_dir.empty() && std::filesystem::is_regular_file(std::filesystem::path(o.baseline_dir) / file, ec))
      p = std::filesystem::path(o.baseline_dir) / file;
    return p;
  };
  // Results past r.files are the missing ones, which never reach the images.
  std::vector<hash::OutputCheck> checks;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const hash::Comparison& c = results[i];
    const std::filesystem::path old_png = hash::pixels_can_decide(c) ? baseline_of(c.file) : std::filesystem::path();
    if (old_png.empty()) {
      checks.push_back(hash::judge_output(c, nullptr, nullptr, nullptr, o.pixels));
      continue;
    }
    const image::Rgba8 fresh = image::read_png(r.files[i]), old = image::read_png(old_png);
    checks.push_back(hash::judge_output(c, expected.find(c.file), &fresh, &old, o.pixels));
  }

  int passed = 0, by_pixels = 0, near = 0, failed = 0;
  const std::filesystem::path failures = out / "check-failures";
  std::error_code ec_clean;
  std::filesystem::remove_all(failures, ec_clean);  // images of an earlier check in the same --out
  const std::string no_image = o.baseline_dir.empty() ? "" : "; no baseline image in " + o.baseline_dir;
  for (std::size_t i = 0; i < checks.size(); ++i) {
    const hash::OutputCheck& k = checks[i];
    const hash::Comparison& c = k.hash;
    const char* file = c.file.c_str();
    switch (k.verdict) {
      case hash::Verdict::pass:
        ++passed;
        if (k.basis == hash::Basis::pixels) {
          ++by_pixels;
          if (!o.quiet)
            std::printf("pass (pixels) %s: %s; phash %d bit(s)\n", file, hash::pixel_summary(k.diff, o.pixels).c_str(),
                        c.distance);
        }
        break;
      case hash::Verdict::near:
        ++near;
        std::printf("near%s %s: phash %d bit(s) from baseline %zu (tolerance %d)%s\n", o.strict ? " (strict: FAIL)" : "",
                    file, c.distance, c.closest + 1, o.tolerance, no_image.c_str());
        break;
      case hash::Verdict::missing:
        ++failed;
        std::printf("MISSING %s: in %s but not rendered\n", file, o.hashes.c_str());
        break;
      case hash::Verdict::unlisted:
      case hash::Verdict::fail: {
        ++failed;
        const std::string img = write_failure_images(failures, r.files[i], c.file, o.baseline_dir).string();
        if (k.verdict == hash::Verdict::unlisted) {
          std::printf("UNLISTED %s: rendered but not in %s (image: %s)\n", file, o.hashes.c_str(), img.c_str());
          break;
        }
        switch (k.basis) {
          case hash::Basis::pixels:
            std::printf("FAIL %s: %s; phash %d bit(s); see %s\n", file, hash::pixel_summary(k.diff, o.pixels).c_str(),
                        c.distance, img.c_str());
            break;
          case hash::Basis::size:
            std::printf("FAIL %s: size %dx%d, baseline image %dx%d; see %s\n", file, k.diff.width, k.diff.height,
                        k.diff.baseline_width, k.diff.baseline_height, img.c_str());
            break;
          case hash::Basis::stale_baseline:
            std::printf("FAIL %s: its image in %s is none of the accepted baselines of %s (written by another bless?"
                        " write both again with `cardan render SCENE --write-hashes %s --baseline-dir %s`); see %s\n",
                        file, o.baseline_dir.c_str(), o.hashes.c_str(), o.hashes.c_str(), o.baseline_dir.c_str(),
                        img.c_str());
            break;
          default:
            std::printf("FAIL %s: phash %d bits from the closest baseline (tolerance %d)%s; see %s\n", file, c.distance,
                        o.tolerance, no_image.c_str(), img.c_str());
        }
        break;
      }
    }
  }
  if (!o.quiet)
    for (const std::string& why : r.skipped) std::printf("note: not checked, it writes no PNG: %s\n", why.c_str());
  const std::string pixel_note = by_pixels > 0 ? " (" + std::to_string(by_pixels) + " within the pixel tolerance)" : "";
  std::printf("check: %d passed%s, %d near, %d failed\n", passed, pixel_note.c_str(), near, failed);
  const bool ok = failed == 0 && !(o.strict && near > 0);

  if (!o.report.empty()) {
    const std::vector<bool> shown = hash::outputs_with_images(checks);
    std::vector<hash::ReportOutput> rows;
    for (std::size_t i = 0; i < checks.size(); ++i) {
      hash::ReportOutput row{checks[i], {}};
      if (shown[i]) {
        row.images.new_png = slurp(r.files[i]);
        if (const std::filesystem::path old_png = baseline_of(checks[i].hash.file); !old_png.empty()) {
          row.images.baseline_png = slurp(old_png);
          row.images.difference_png = png_bytes(
              hash::difference_image(image::read_png(r.files[i]), image::read_png(old_png)), out / "check-report.png");
        }
      }
      rows.push_back(std::move(row));
    }
    hash::ReportHeader header{o.scene, o.hashes, o.baseline_dir, library.stack.label(), stack.label(),
                              o.tolerance, o.strict, o.pixels};
    io::make_parent_dirs(o.report);
    io::AtomicFile page(o.report, true);
    page.stream() << hash::report_html(header, rows);
    page.commit();
    if (!o.quiet) std::fprintf(stderr, "cardan: report in %s\n", o.report.c_str());
  }
  if (!o.quiet) {
    if (library.stack.label() != stack.label())
      std::fprintf(stderr, "cardan: baselines from %s; this run: %s\n", library.stack.label().c_str(),
                   stack.label().c_str());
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
      "Each output file passes when its pixel SHA-256 is one of the library's accepted ones. Otherwise,\n"
      "when --baseline-dir holds its baseline image (under the library's `file` path), it passes when\n"
      "at most --pixel-fraction of the pixels differ and no channel by more than --pixel-tolerance,\n"
      "and fails on more, on another size, or when that image is not an accepted baseline itself.\n"
      "Without a baseline image it is \"near\" when its 256-bit phash is within --tolerance bits of an\n"
      "accepted phash (a failure with --strict), and fails otherwise. Files rendered but not listed,\n"
      "or listed but not rendered, fail too. For a failure, <out>/check-failures/<file>.new.png is\n"
      "written and, with a baseline image, .baseline.png and .diff.png (new | baseline | difference).\n"
      "--report writes one HTML page with the numbers and the images. Exit status 0 when all pass.\n"
      "Only PNGs are checked: videos, PDFs and SVGs are not rendered (an output with no PNG is noted).\n"
      "Libraries are written by `cardan render SCENE --write-hashes PATH` (--add-hashes for an\n"
      "alternate baseline; --baseline-dir DIR also copies the images). Use the same --set overrides.\n"
      "Example:\n"
      "  cardan render scenes/double.toml --set 'output[0].t_end=1' --write-hashes double.hashes --baseline-dir base\n"
      "  cardan check scenes/double.toml --set 'output[0].t_end=1' --hashes double.hashes --baseline-dir base \\\n"
      "      --report out/check.html");
  cmd->add_option("scene", o->scene, "Scene file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--hashes", o->hashes, "Hash library (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--tolerance", o->tolerance, "phash bits that still count as near (default 2)")
      ->check(CLI::Range(0, 256));
  cmd->add_flag("--strict", o->strict, "Near is a failure (passes within the pixel tolerance still pass)");
  auto* dir = cmd->add_option("--baseline-dir", o->baseline_dir,
                              "Folder of baseline images under the library's file paths: they decide by pixels when "
                              "the SHA-256 differs")
                  ->check(CLI::ExistingDirectory);
  cmd->add_option("--pixel-fraction", o->pixels.fraction,
                  "With --baseline-dir: the largest fraction of pixels that may differ (default 0.01 = 1%)")
      ->check(CLI::Range(0.0, 1.0))
      ->needs(dir);
  cmd->add_option("--pixel-tolerance", o->pixels.channel,
                  "With --baseline-dir: the largest difference of any channel of any pixel, in levels of 0..255 "
                  "(default 3)")
      ->check(CLI::Range(0, 255))
      ->needs(dir);
  cmd->add_option("--report", o->report, "Write a self-contained HTML page of the check (images embedded) to this file");
  cmd->add_option("--baseline", o->renamed_baseline)->group("");  // renamed --baseline-dir: refused with a message
  cmd->add_option("--out", o->out, "Folder for the new renders (default: a temporary folder, kept on failure)");
  cmd->add_option("--only", o->only, "Check only the output of this name");
  cmd->add_option("--threads", o->threads, "Threads (default: the number of cores)")->check(CLI::Range(1, 256));
  cmd->add_option("--set", o->overrides, "Override a scene value: KEY=VALUE, KEY a toml path, VALUE a TOML literal");
  cmd->add_flag("-q,--quiet", o->quiet, "Print only the failures, near ones and the summary");
  cmd->callback([o] { run_check(*o); });
}

}  // namespace cardan::app
