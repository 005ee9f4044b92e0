// `cardan sweep`: the Poincare map of every value of a scene's [sweep], in parallel, shardable;
// `cardan merge`: join shard files into the file an unsharded run writes, byte for byte.
//
// File format: a header `index,value,n,t,<state columns>` then one row per point, ordered by
// sweep index, then n. A shard file starts with one line
//   # cardan sweep shard I/N of V values: i,j,k
// naming the value indices it holds, which `merge` checks cover 0..V-1 exactly once.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "app/commands.hpp"
#include "app/common.hpp"
#include "integrate/poincare.hpp"
#include "io/atomic_file.hpp"
#include "output/trajectory_csv.hpp"
#include "scene/scene.hpp"

namespace cardan::app {

namespace {

struct SweepOptions {
  std::string scene, out, shard;
  std::vector<std::string> overrides;
  int threads = 0;
  bool quiet = false;
};

Shard parse_shard(const std::string& text) {
  Shard s;
  if (text.empty()) return s;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> s.index >> slash >> s.count) || slash != '/' || s.count < 1 || s.index < 1 || s.index > s.count ||
      !in.eof()) {
    throw std::runtime_error("--shard " + text + ": expected I/N with 1 <= I <= N, e.g. --shard 2/4");
  }
  return s;
}

void run_sweep_command(const SweepOptions& o) {
  const SceneSpec spec = load_scene(o.scene, o.overrides);
  print_warnings(spec, o.quiet);
  if (!spec.sweep) throw std::runtime_error(o.scene + ": the scene has no [sweep] table");
  if (!spec.poincare) throw std::runtime_error(o.scene + ": a sweep computes Poincare maps: add a [poincare] table");
  const Shard shard = parse_shard(o.shard);
  const int threads = o.threads;  // 0: balanced over all cores
  std::filesystem::path path = o.out;
  if (path.empty()) {
    path = std::filesystem::path("out") / spec.name /
           (shard.count == 1 ? std::string("sweep.csv")
                             : "sweep.shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) + ".csv");
  }
  const bool show = !o.quiet && isatty_stderr();
  const auto results = run_sweep(spec, threads, shard, [&](std::size_t done, std::size_t total) {
    if (show) std::fprintf(stderr, "\rcardan: sweep %zu/%zu values", done, total);
  });
  if (show) std::fprintf(stderr, "\n");

  io::AtomicFile file(path);
  std::ostream& out = file.stream();
  if (shard.count > 1) {
    out << "# cardan sweep shard " << shard.index << '/' << shard.count << " of " << spec.sweep->values.size()
        << " values:";
    for (std::size_t k = 0; k < results.size(); ++k) out << (k ? "," : " ") << results[k].index;
    out << '\n';
  }
  const Model model = Model::compile(spec.model);
  out << "index,value,n,t";
  for (const auto& c : model.state_names()) out << ',' << c;
  out << '\n';
  int failed = 0;
  for (const auto& r : results) {
    if (!r.error.empty()) {
      ++failed;
      std::fprintf(stderr, "cardan: sweep: %s = %s: %s\n", spec.sweep->key.c_str(), io::format_double(r.value).c_str(),
                   r.error.c_str());
    }
    const std::string prefix = std::to_string(r.index) + ',' + io::format_double(r.value);
    std::string line;
    for (std::int64_t i = 0; i < r.points.count(); ++i) {
      const auto row = r.points.row(i);
      line = prefix;
      line += ',' + std::to_string(static_cast<std::int64_t>(row[0]));
      for (std::size_t c = 1; c < row.size(); ++c) (line += ',') += io::format_double(row[c]);
      line += '\n';
      out << line;
    }
  }
  file.commit();
  if (!o.quiet) {
    std::int64_t points = 0, evals = 0;
    for (const auto& r : results) points += r.points.count(), evals += r.points.stats.rhs_evals;
    std::fprintf(stderr, "cardan: %s: %zu values, %lld points, %lld rhs evaluations -> %s\n", spec.name.c_str(),
                 results.size(), static_cast<long long>(points), static_cast<long long>(evals), path.string().c_str());
  }
  if (failed) throw std::runtime_error(std::to_string(failed) + " sweep value(s) stopped early; their points so far are kept");
}

struct MergeOptions {
  std::string out;
  std::vector<std::string> parts;
};

void run_merge(const MergeOptions& o) {
  std::string header;
  std::size_t total = 0;
  std::map<std::size_t, std::string> blocks;  // index -> its rows
  for (const auto& part : o.parts) {
    std::ifstream in(part);
    if (!in) throw std::runtime_error("merge: cannot read " + part);
    std::string line;
    if (!std::getline(in, line) || line.rfind("# cardan sweep shard ", 0) != 0) {
      throw std::runtime_error("merge: " + part + ":1: not a shard file (no '# cardan sweep shard' line)");
    }
    const auto of = line.find(" of "), colon = line.find(" values:");
    if (of == std::string::npos || colon == std::string::npos) throw std::runtime_error("merge: " + part + ":1: bad shard line");
    const std::size_t values = std::stoul(line.substr(of + 4, colon - of - 4));
    if (total && values != total) throw std::runtime_error("merge: " + part + ": shards of different sweeps");
    total = values;
    std::vector<std::size_t> declared;
    std::istringstream list(line.substr(colon + 8));
    for (std::string item; std::getline(list, item, ',');) {
      if (!item.empty()) declared.push_back(std::stoul(item));
    }
    for (std::size_t idx : declared) {
      if (!blocks.emplace(idx, std::string()).second) {
        throw std::runtime_error("merge: value " + std::to_string(idx) + " appears in more than one part (" + part + ")");
      }
    }
    if (!std::getline(in, line)) throw std::runtime_error("merge: " + part + ":2: missing header");
    if (!header.empty() && line != header) throw std::runtime_error("merge: " + part + ":2: header differs from the other parts");
    header = line;
    std::size_t lineno = 2;
    while (std::getline(in, line)) {
      ++lineno;
      const std::size_t idx = std::stoul(line.substr(0, line.find(',')));
      auto it = blocks.find(idx);
      if (it == blocks.end() || std::find(declared.begin(), declared.end(), idx) == declared.end()) {
        throw std::runtime_error("merge: " + part + ":" + std::to_string(lineno) + ": row of value " + std::to_string(idx) +
                                 " that the shard line does not declare");
      }
      (it->second += line) += '\n';
    }
  }
  if (blocks.size() != total) {
    std::string missing;
    for (std::size_t i = 0; i < total; ++i) if (!blocks.count(i)) missing += " " + std::to_string(i);
    throw std::runtime_error("merge: values missing from the parts:" + missing);
  }
  io::AtomicFile file(o.out);
  file.stream() << header << '\n';
  for (const auto& [idx, rows] : blocks) file.stream() << rows;
  file.commit();
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand("sweep", "Poincare maps for every value of the scene's [sweep], in parallel");
  cmd->footer(
      "Examples:\n"
      "  cardan sweep scenes/kseries.toml --threads 2\n"
      "  cardan sweep scenes/kseries.toml --shard 1/2 && cardan sweep scenes/kseries.toml --shard 2/2\n"
      "  cardan merge out/kseries/sweep.csv out/kseries/sweep.shard-*-of-2.csv\n"
      "Each value's points are those of a run of that value alone, for any --threads and sharding.");
  cmd->add_option("scene", o->scene, "Scene with [sweep] and [poincare] tables")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "Output CSV (default out/<scene>/sweep.csv, or sweep.shard-I-of-N.csv)");
  cmd->add_option("--threads", o->threads, "Worker threads (default: all cores, more workers when that evens out the rounds: 9 values on 2 cores run as 3)");
  cmd->add_option("--shard", o->shard, "Run only part I of N (values I-1, I-1+N, ...), for job arrays");
  cmd->add_option("--set", o->overrides, "Override a scene value: KEY=VALUE");
  cmd->add_flag("-q,--quiet", o->quiet, "No progress or summary");
  cmd->callback([o] { run_sweep_command(*o); });

  auto m = std::make_shared<MergeOptions>();
  CLI::App* merge = app.add_subcommand("merge", "Join sweep shard files into the file an unsharded run writes");
  merge->footer("Example:\n  cardan merge out/kseries/sweep.csv out/kseries/sweep.shard-1-of-2.csv out/kseries/sweep.shard-2-of-2.csv");
  merge->add_option("out", m->out, "Merged CSV to write")->required();
  merge->add_option("parts", m->parts, "Shard files")->required()->check(CLI::ExistingFile);
  merge->callback([m] { run_merge(*m); });
}

}  // namespace cardan::app
