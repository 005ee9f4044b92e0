// `cardan scan`: the chaos indicator of every cell of a scene's [scan], in parallel, shardable,
// into a scan file (output/scan_csv.hpp) whose bytes do not depend on the thread count: the
// cells are collected, then written in cell order, as CSV or as a NumPy archive (--npz, or an
// --out name ending in .npz: output/scan_npz.hpp). `cardan merge` joins the shards.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "app/commands.hpp"
#include "io/atomic_file.hpp"
#include "io/format.hpp"
#include "output/scan_csv.hpp"
#include "output/scan_npz.hpp"
#include "runs/scan.hpp"

namespace cardan::app {

namespace {

struct ScanCommandOptions {
  SceneArgs scene;
  std::string out, shard;
  bool npz = false;
};

// "42 s", "7 min 56 s", "2 h 03 min": a duration for the progress line.
std::string duration_text(double seconds) {
  char s[32];
  const long t = std::lround(seconds);
  if (t < 60) std::snprintf(s, sizeof s, "%ld s", t);
  else if (t < 3600) std::snprintf(s, sizeof s, "%ld min %02ld s", t / 60, t % 60);
  else std::snprintf(s, sizeof s, "%ld h %02ld min", t / 3600, (t % 3600) / 60);
  return s;
}

void run_scan_command(const ScanCommandOptions& o) {
  const SceneSpec spec = load(o.scene);
  if (!spec.scan) throw std::runtime_error(o.scene.scene + ": the scene has no [scan] table");
  runs::Shard shard;
  try {
    shard = runs::parse_shard(o.shard);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const std::size_t cells = runs::scan_shard_cells(*spec.scan, shard).size();
  if (cells == 0)
    throw UsageError("--shard " + shard.text() + ": the scan has only " + std::to_string(spec.scan->cells()) +
                     " cells, so this shard would hold none");
  std::filesystem::path path = o.out;
  if (o.npz && !path.empty() && path.extension() != ".npz")
    throw UsageError("--npz writes a NumPy archive: name it --out " + path.replace_extension(".npz").string() + ", or leave --npz out for CSV");
  const std::string ext = o.npz ? ".npz" : ".csv";
  if (path.empty())
    path = std::filesystem::path("out") / spec.name /
           (shard.count == 1 ? "scan" + ext
                             : "scan.shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) + ext);
  const bool npz = path.extension() == ".npz";
  // The file is opened first: a folder that cannot be written stops the scan before it runs.
  io::AtomicFile file(path);
  const double threshold = runs::verdict_threshold(spec.scan->settings());
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  const bool show = show_progress(o.scene.quiet);
  runs::ScanOptions so;
  so.threads = o.scene.threads;
  so.shard = shard;
  so.progress = [&](std::size_t done, std::size_t total) {
    if (!show) return;
    const double t = elapsed(), rate = static_cast<double>(done) / t;
    std::fprintf(stderr, "\rcardan: scan %zu/%zu cells, %.3g cells/s, %s left   ", done, total, rate,
                 duration_text(static_cast<double>(total - done) / rate).c_str());
  };
  std::vector<runs::ScanCell> result;
  try {
    result = runs::run_scan(spec, so);
  } catch (...) {
    if (show) std::fprintf(stderr, "\n");
    throw;
  }
  if (show) std::fprintf(stderr, "\n");
  const auto written = std::chrono::steady_clock::now();
  const io::Provenance provenance = output::scan_provenance(spec, threshold, shard);
  if (npz) output::write_scan_npz(file.stream(), provenance, result);
  else output::write_scan_csv(file.stream(), provenance, result);
  file.commit();
  if (o.scene.verbose)
    std::fprintf(stderr, "cardan: debug: %s: %zu cells written in %.3f s (%s)\n", path.string().c_str(), result.size(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - written).count(),
                 npz ? "npz" : "csv");
  if (!o.scene.quiet) {
    std::size_t chaotic = 0;
    long long evals = 0;
    for (const auto& c : result) chaotic += c.chaotic, evals += c.evaluations;
    std::fprintf(stderr, "cardan: %s: %zu cells (%zu chaotic, %s > %s), %lld rhs evaluations, %s -> %s\n", spec.name.c_str(),
                 result.size(), chaotic, std::string(name_of(spec.scan->indicator, indicator_names)).c_str(),
                 format_number(threshold).c_str(), evals, duration_text(elapsed()).c_str(), path.string().c_str());
  }
}

}  // namespace

void add_scan_command(CLI::App& app) {
  auto o = std::make_shared<ScanCommandOptions>();
  CLI::App* cmd = app.add_subcommand("scan", "The chaos indicator over the scene's [scan] plane, cell by cell, in parallel");
  cmd->footer(
      "Examples:\n"
      "  cardan scan scenes/kseries_scan.toml --threads 2\n"
      "  cardan scan scenes/kseries_scan.toml --shard 1/2 && cardan scan scenes/kseries_scan.toml --shard 2/2\n"
      "  cardan merge out/kseries_scan/scan.csv out/kseries_scan/scan.shard-*-of-2.csv\n"
      "  cardan scan scenes/kseries_scan.toml --npz      # out/kseries_scan/scan.npz, for numpy.load\n"
      "One row per cell (ix,iy,x,y,indicator,verdict,time,evaluations), y major: cell c = iy * nx + ix.\n"
      "Shard I/N holds the cells with c % N == I - 1. The bytes are the same for any --threads,\n"
      "sharding and CARDAN_LANES (docs/ensembles.md). A cell in numerical trouble stops the scan, naming the cell, and writes nothing.\n"
      "--npz (or an --out name ending in .npz) writes the cells as a NumPy archive instead:\n"
      "numpy.load(f)[\"cells\"], a structured array in cell order, the record in [\"provenance\"].");
  add_scene_args(cmd, o->scene);
  cmd->add_option("--out", o->out, "Output file (default out/<scene>/scan.csv, or scan.shard-I-of-N.csv); a name ending in .npz writes NumPy");
  cmd->add_flag("--npz", o->npz, "Write a NumPy archive (.npz) instead of CSV: out/<scene>/scan.npz, or scan.shard-I-of-N.npz");
  add_threads(cmd, o->scene.threads,
              "Worker threads, each integrating cells in vector lanes (4 with AVX2, 2 with SSE2, CARDAN_LANES=1|2|4 "
              "forces it; chains of up to 3 links) (default: all cores, the lanes filled first)");
  cmd->add_option("--shard", o->shard, "Run only part I of N (the cells c with c % N == I - 1), for job arrays");
  cmd->callback([o] { run_scan_command(*o); });
}

}  // namespace cardan::app
