// `cardan slurm`: run a shardable subcommand (`sweep`, `scan`, `attractors`) on a Slurm cluster as a
// job array of N shards plus a merge job that waits for all of them.
//
// Files, in DIR (default out/<scene>/slurm/):
//   <cmd>.array.sbatch   #SBATCH --array=1-N; task I runs `cardan <cmd> SCENE --shard I/N`
//                        into parts/<cmd>.shard-I-of-N.csv (.npz, .json: below). N is written into the script, not
//                        read from Slurm, so `sbatch --array=2 <cmd>.array.sbatch` reruns shard 2
//                        alone and its part is the same.
//   <cmd>.merge.sbatch   `cardan merge <cmd>.csv parts/...` naming every part, so a missing part
//                        stops the merge instead of leaving a value out; for attractors
//                        `cardan attractors SCENE --merge parts/... --json attractors.json`, which
//                        identifies every shard's starts together (parts and result are .json;
//                        with --npz a scan's are .npz).
//   logs/                the jobs' stdout and stderr (%A_%a per array task, %j for the merge).
// The scripts are written under a temporary name and renamed (io::AtomicFile), then made
// executable.
// --submit runs `sbatch --parsable` on the array, then on the merge with
// --dependency=afterok:<array job id>: the merge starts only if every task exits 0 (a failed or
// cancelled task leaves it pending for ever: rerun the task, then submit the merge script again).
// Every path in the scripts is absolute (the cardan binary, the scene, DIR), since jobs run on
// other nodes, possibly from another working folder; they assume a filesystem shared with them.
//
// A shardable subcommand is one entry of sharded_commands(): its name, and how many independent
// pieces of work a scene gives it (which bounds --tasks and checks the scene before submitting).
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <poll.h>
#include <spawn.h>
#include <sstream>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>

#include "app/commands.hpp"
#include "basins/basins.hpp"
#include "io/atomic_file.hpp"
#include "io/format.hpp"
#include "scene/scene.hpp"

extern char** environ;

namespace cardan::app {

namespace {

namespace fs = std::filesystem;

// A subcommand that takes `--shard I/N`, and how its parts are joined: `cardan merge` (sweep,
// scan), or the command itself with --merge (attractors, whose merge identifies the cells).
struct ShardedCommand {
  std::string name;
  // The number of shardable pieces of work of the scene; throws if the scene cannot run it.
  std::size_t (*pieces)(const SceneSpec& spec, const std::string& scene);
  std::string piece_word;    // what the pieces are: "values", "cells", "starts"
  std::string ext;           // of the parts and the merged file
  std::string out_option;    // names a shard's file
  bool self_merge = false;   // merged by `cardan <name> SCENE --merge PARTS --json MERGED`
};

std::size_t sweep_pieces(const SceneSpec& spec, const std::string& scene) {
  if (!spec.sweep) throw std::runtime_error(scene + ": the scene has no [sweep] table");
  if (!spec.poincare) throw std::runtime_error(scene + ": a sweep computes Poincare maps: add a [poincare] table");
  return spec.sweep->values.size();
}

std::size_t scan_pieces(const SceneSpec& spec, const std::string& scene) {
  if (!spec.scan) throw std::runtime_error(scene + ": the scene has no [scan] table");
  return spec.scan->cells();
}

std::size_t attractors_pieces(const SceneSpec& spec, const std::string&) {
  try {
    basins::check_basin_scene(spec);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());
  }
  return spec.scan->cells();
}

const std::vector<ShardedCommand>& sharded_commands() {
  static const std::vector<ShardedCommand> commands{{"sweep", sweep_pieces, "values", ".csv", "--out"},
                                                    {"scan", scan_pieces, "cells", ".csv", "--out"},
                                                    {"attractors", attractors_pieces, "starts", ".json", "--json", true}};
  return commands;
}

struct SlurmOptions {
  std::string scene, out, partition, time, cardan, command = "sweep";
  std::vector<std::string> overrides;
  int tasks = 0, cpus = 1;
  bool submit = false, npz = false;
};

// Throws unless `value` can stand in an #SBATCH line as is: sbatch splits those lines at blanks
// and expands %-patterns in file names, and a newline would end the line.
void check_sbatch_word(const std::string& what, const std::string& value) {
  for (char c : value) {
    if (std::isspace(static_cast<unsigned char>(c)) || c == '\'' || c == '"' || c == '%' || c == '\\') {
      throw std::runtime_error(what + " '" + value +
                               "': #SBATCH lines cannot hold blanks, quotes, backslashes or '%'; choose another");
    }
  }
}

// Slurm time limits: minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS.
void check_time(const std::string& t) {
  const bool ok = !t.empty() && std::all_of(t.begin(), t.end(), [](char c) {
    return std::isdigit(static_cast<unsigned char>(c)) || c == ':' || c == '-';
  });
  if (!ok) throw std::runtime_error("--time " + t + ": expected a Slurm time limit, e.g. 30, 1:30:00 or 2-00:00:00");
}

// A job name from the scene name: letters, digits, '.', '_' and '-' kept, the rest '_'.
std::string job_word(const std::string& s) {
  std::string out = s;
  for (char& c : out) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') c = '_';
  }
  return out;
}

struct Plan {
  fs::path dir, array_script, merge_script, merged;
  std::vector<fs::path> parts;
  std::string array_text, merge_text;
};

fs::path part_path(const fs::path& dir, const std::string& cmd, const std::string& ext, const std::string& index, int tasks) {
  return dir / "parts" / (cmd + ".shard-" + index + "-of-" + std::to_string(tasks) + ext);
}

// The #SBATCH lines both scripts share.
std::string common_directives(const SlurmOptions& o, const std::string& job_name, const fs::path& log_stem) {
  std::ostringstream s;
  s << "#SBATCH --job-name=" << job_name << '\n';
  if (!o.time.empty()) s << "#SBATCH --time=" << o.time << '\n';
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << '\n';
  s << "#SBATCH --output=" << log_stem.string() << ".out\n";
  s << "#SBATCH --error=" << log_stem.string() << ".err\n";
  return s.str();
}

Plan make_plan(const SlurmOptions& o) {
  Plan p;
  const auto& commands = sharded_commands();
  const auto it = std::find_if(commands.begin(), commands.end(), [&](const auto& c) { return c.name == o.command; });
  if (it == commands.end()) throw std::runtime_error("--command " + o.command + ": not a shardable command");
  const std::string& cmd = it->name;
  if (o.npz && cmd != "scan") throw std::runtime_error("--npz: NumPy archives hold a scan's cells; --command " + cmd + " writes " + it->ext);
  const std::string ext = o.npz ? ".npz" : it->ext;

  const SceneSpec spec = load_scene(o.scene, o.overrides);
  const std::size_t pieces = it->pieces(spec, o.scene);
  // One shard is not a shard file (cardan writes the unsharded file), so merge would refuse it.
  if (o.tasks < 2) {
    throw std::runtime_error("--tasks must be at least 2; for one job: sbatch --wrap 'cardan " + cmd + " SCENE'");
  }
  if (static_cast<std::size_t>(o.tasks) > pieces) {
    throw std::runtime_error("--tasks " + std::to_string(o.tasks) + ": the scene's " + cmd + " has only " +
                             std::to_string(pieces) + " " + it->piece_word + "; more tasks would have nothing to do");
  }
  if (o.cpus < 1) throw std::runtime_error("--cpus-per-task must be at least 1");
  if (!o.time.empty()) check_time(o.time);
  if (!o.partition.empty()) check_sbatch_word("--partition", o.partition);

  fs::path cardan = o.cardan.empty() ? fs::read_symlink("/proc/self/exe") : fs::absolute(o.cardan);
  if (::access(cardan.c_str(), X_OK) != 0) {
    throw std::runtime_error("--cardan " + cardan.string() + ": not an executable file: " + std::strerror(errno));
  }
  const fs::path scene = fs::canonical(o.scene);
  p.dir = fs::absolute(o.out.empty() ? fs::path("out") / spec.name / "slurm" : fs::path(o.out)).lexically_normal();
  if (!p.dir.has_filename()) p.dir = p.dir.parent_path();  // a trailing '/'
  check_sbatch_word("--out", p.dir.string());
  p.array_script = p.dir / (cmd + ".array.sbatch");
  p.merge_script = p.dir / (cmd + ".merge.sbatch");
  p.merged = p.dir / (cmd + ext);
  for (int i = 1; i <= o.tasks; ++i) p.parts.push_back(part_path(p.dir, cmd, ext, std::to_string(i), o.tasks));

  const std::string tasks = std::to_string(o.tasks), name = job_word(spec.name);
  std::string run = shell_quote(cardan.string()) + ' ' + cmd + ' ' + shell_quote(scene.string());
  for (const auto& s : o.overrides) run += " --set " + shell_quote(s);

  // The part of task $task: its path with the shell variable in place of the index.
  const std::string part = part_path(p.dir, cmd, ext, "@", o.tasks).string();
  const std::size_t at = part.rfind('@');
  std::ostringstream a;
  a << "#!/bin/bash\n"
    << "# Written by `cardan slurm`: shard $SLURM_ARRAY_TASK_ID of " << tasks << " of the " << cmd << " of "
    << scene.string() << ".\n"
    << "# Submit with sbatch; `sbatch --array=I " << p.array_script.filename().string()
    << "` reruns shard I alone.\n"
    << common_directives(o, "cardan-" + name + "-" + cmd, p.dir / "logs" / (cmd + "-%A_%a"))
    << "#SBATCH --array=1-" << tasks << '\n'
    << "#SBATCH --cpus-per-task=" << o.cpus << '\n'
    << "set -euo pipefail\n"
    << "task=${SLURM_ARRAY_TASK_ID:?not a job array task: submit this script with sbatch}\n"
    << "exec " << run << " --threads " << o.cpus << " --shard \"$task/" << tasks << "\" " << it->out_option << ' '
    << shell_quote(part.substr(0, at)) << "\"$task\"" << shell_quote(part.substr(at + 1)) << '\n';
  p.array_text = a.str();

  std::ostringstream m;
  m << "#!/bin/bash\n"
    << "# Written by `cardan slurm`: joins the " << tasks << " parts of the " << cmd << " of " << scene.string()
    << " into " << p.merged.filename().string() << ".\n"
    << common_directives(o, "cardan-" + name + "-merge", p.dir / "logs" / "merge-%j")
    << "set -euo pipefail\n"
    << "exec ";
  if (it->self_merge) m << run << " --threads 1 --json " << shell_quote(p.merged.string()) << " --merge";
  else m << shell_quote(cardan.string()) << " merge " << shell_quote(p.merged.string());
  for (const auto& part : p.parts) m << " \\\n  " << shell_quote(part.string());
  m << '\n';
  p.merge_text = m.str();
  return p;
}

// Writes an executable script under a temporary name, then renames it.
void write_script(const fs::path& path, const std::string& text) {
  io::AtomicFile file(path);
  file.stream() << text;
  file.commit();
  fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec, fs::perm_options::add);
}

struct Run {
  int status = 0;  // exit status, or 128 + signal
  std::string out, err;
};

// Runs `argv` (found on PATH) and collects its stdout and stderr; throws if it cannot start.
Run run_program(const std::vector<std::string>& argv) {
  int out_pipe[2], err_pipe[2];
  if (::pipe(out_pipe) != 0 || ::pipe(err_pipe) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], 2);
  for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]}) posix_spawn_file_actions_addclose(&actions, fd);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  if (rc != 0) {
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    if (rc == ENOENT) {
      throw std::runtime_error(argv[0] + " not found on PATH: --submit needs the Slurm client commands "
                               "(Debian: apt-get install slurm-client); without --submit, cardan slurm only writes the scripts");
    }
    throw std::runtime_error("cannot run " + argv[0] + ": " + std::strerror(rc));
  }
  Run r;
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&r.out, &r.err};
  for (int open = 2; open > 0;) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int k = 0; k < 2; ++k) {
      if (fds[k].fd < 0 || !(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buf[4096];
      const ssize_t n = ::read(fds[k].fd, buf, sizeof buf);
      if (n > 0) {
        sinks[k]->append(buf, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[k].fd);
        fds[k].fd = -1;
        --open;
      }
    }
  }
  int wstatus = 0;
  while (::waitpid(pid, &wstatus, 0) < 0 && errno == EINTR) {
  }
  r.status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus);
  return r;
}

// Submits `script` with sbatch --parsable (plus `extra` options) and returns the job id.
std::string sbatch(const fs::path& script, const std::vector<std::string>& extra) {
  std::vector<std::string> argv{"sbatch", "--parsable"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  argv.push_back(script.string());
  const Run r = run_program(argv);
  std::string err = r.err;
  while (!err.empty() && err.back() == '\n') err.pop_back();
  if (r.status != 0) {
    throw std::runtime_error("sbatch " + script.string() + " failed (exit status " + std::to_string(r.status) +
                             ")" + (err.empty() ? std::string() : ":\n" + err));
  }
  // --parsable prints "jobid" or "jobid;cluster".
  const std::string id = r.out.substr(0, r.out.find_first_of(";\n"));
  if (id.empty() || !std::all_of(id.begin(), id.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); })) {
    throw std::runtime_error("sbatch " + script.string() + ": expected a job id on stdout, got '" + r.out + "'");
  }
  return id;
}

void run_slurm(const SlurmOptions& o) {
  const Plan p = make_plan(o);
  for (const char* sub : {"parts", "logs"}) {
    std::error_code ec;
    fs::create_directories(p.dir / sub, ec);
    if (ec) throw std::runtime_error("cannot create folder " + (p.dir / sub).string() + ": " + ec.message());
  }
  write_script(p.array_script, p.array_text);
  write_script(p.merge_script, p.merge_text);
  std::printf("cardan: slurm: wrote %s (%d tasks) and %s\n", p.array_script.c_str(), o.tasks, p.merge_script.c_str());
  if (!o.submit) {
    std::printf("Submit with:\n  jid=$(sbatch --parsable %s)\n  sbatch --dependency=afterok:$jid %s\n",
                shell_quote(p.array_script.string()).c_str(), shell_quote(p.merge_script.string()).c_str());
    return;
  }
  // A merge that never runs must not leave an older result looking like this run's.
  std::error_code ec;
  fs::remove(p.merged, ec);
  for (const auto& part : p.parts) fs::remove(part, ec);
  const std::string array_id = sbatch(p.array_script, {});
  std::printf("cardan: slurm: array job %s (%d tasks) -> %s\n", array_id.c_str(), o.tasks, (p.dir / "parts").c_str());
  std::fflush(stdout);
  std::string merge_id;
  try {
    merge_id = sbatch(p.merge_script, {"--dependency=afterok:" + array_id});
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string(e.what()) + "\nthe array job " + array_id +
                             " is queued; submit the merge by hand: sbatch --dependency=afterok:" + array_id + " " +
                             shell_quote(p.merge_script.string()));
  }
  std::printf("cardan: slurm: merge job %s (after array job %s succeeds) -> %s\n", merge_id.c_str(), array_id.c_str(),
              p.merged.c_str());
}

}  // namespace

void add_slurm_command(CLI::App& app) {
  auto o = std::make_shared<SlurmOptions>();
  CLI::App* cmd = app.add_subcommand("slurm", "Run a sweep (or a scan, or attractors) on a Slurm cluster: a job array of shards, then a merge job");
  cmd->footer(
      "Examples:\n"
      "  cardan slurm scenes/kseries.toml --tasks 9 --time 2:00:00 --submit\n"
      "  cardan slurm scenes/kseries.toml --tasks 3 --set poincare.periods=4000 --out /scratch/$USER/kseries\n"
      "  cardan slurm scenes/kseries_scan.toml --command scan --tasks 16 --cpus-per-task 4 --submit\n"
      "  cardan slurm scenes/kseries_scan.toml --command scan --tasks 16 --npz\n"
      "  cardan slurm scenes/basins.toml --command attractors --tasks 8 --cpus-per-task 4 --submit\n"
      "Writes DIR/sweep.array.sbatch (task I runs --shard I/N into DIR/parts/), DIR/sweep.merge.sbatch\n"
      "(cardan merge of every part into DIR/sweep.csv) and DIR/logs/. --submit submits the array,\n"
      "then the merge with --dependency=afterok on it, after removing DIR's previous parts and\n"
      "sweep.csv; without it, prints the sbatch commands. `sbatch --array=I DIR/sweep.array.sbatch`\n"
      "reruns one failed shard. Paths in the scripts are absolute: DIR, the scene and cardan must be\n"
      "on a filesystem the nodes share. With --command scan the files are scan.*, the shards scan cells\n"
      "(--npz: NumPy archives); with --command attractors they are attractors.*.json, the shards starts of the\n"
      "plane, merged by `cardan attractors SCENE --merge` (the same bytes as one run).");
  cmd->add_option("scene", o->scene, "Scene with [sweep] and [poincare] tables (with --command scan: a [scan] table; attractors: a [scan] plane of starts)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--tasks", o->tasks, "Number of array tasks (shards): 2 to the number of values (scan: cells; attractors: starts)")->required();
  cmd->add_option("--partition", o->partition, "Slurm partition (default: the cluster's default)");
  cmd->add_option("--time", o->time, "Time limit of each job, e.g. 30 (minutes) or 2:00:00 (default: the partition's)");
  cmd->add_option("--cpus-per-task", o->cpus, "CPUs of each array task, and its --threads (default 1)");
  cmd->add_option("--out", o->out, "Folder of the scripts, parts, logs and result (default out/<scene>/slurm)");
  cmd->add_option("--cardan", o->cardan, "cardan binary the jobs run (default: this one)");
  std::vector<std::string> names;
  for (const auto& c : sharded_commands()) names.push_back(c.name);
  cmd->add_option("--command", o->command, "Subcommand to shard (default sweep)")->check(CLI::IsMember(names));
  cmd->add_option("--set", o->overrides, "Override a scene value: KEY=VALUE (passed to every job)");
  cmd->add_flag("--submit", o->submit, "Submit both jobs with sbatch and print their ids");
  cmd->add_flag("--npz", o->npz, "--command scan: the parts and the merged scan as NumPy archives (.npz) instead of CSV");
  cmd->callback([o] { run_slurm(*o); });
}

}  // namespace cardan::app
