#include "io/system.hpp"

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include <sys/resource.h>
#include <unistd.h>

namespace cardan::io {

std::uint64_t available_memory() {
  std::ifstream in("/proc/meminfo");
  std::string key, unit;
  std::uint64_t kb = 0;
  while (in >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024;
  const long pages = sysconf(_SC_AVPHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page) : 0;
}

namespace {

// A file's first word as a number of bytes; nullopt for "max", a missing file or anything else.
std::optional<std::uint64_t> read_bytes(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::uint64_t v = 0;
  if (in >> v) return v;
  return std::nullopt;
}

// The memory cgroup limit that leaves this process the least room: its cgroup's or a parent's
// (cgroup v2: memory.max and memory.current; v1: memory.limit_in_bytes and memory.usage_in_bytes).
void read_cgroup_limit(MemoryFacts& f) {
  namespace fs = std::filesystem;
  std::ifstream in("/proc/self/cgroup");
  std::string line;
  std::uint64_t least_room = 0;
  while (std::getline(in, line)) {
    // "0::/path" (v2) or "4:memory:/path" (v1; the controllers may be a comma list).
    const auto a = line.find(':'), b = a == std::string::npos ? a : line.find(':', a + 1);
    if (b == std::string::npos) continue;
    // Appended, not "," + ...: GCC 12 warns falsely (-Wrestrict) on that chain.
    std::string controllers(1, ',');
    controllers.append(line, a + 1, b - a - 1).append(1, ',');
    const bool v2 = controllers == ",,", v1 = controllers.find(",memory,") != std::string::npos;
    if (!v1 && !v2) continue;
    const fs::path root = v2 ? "/sys/fs/cgroup" : "/sys/fs/cgroup/memory";
    const char* limit_name = v2 ? "memory.max" : "memory.limit_in_bytes";
    const char* used_name = v2 ? "memory.current" : "memory.usage_in_bytes";
    const std::string path = line.substr(b + 1);
    fs::path dir = (root / fs::path(path).relative_path()).lexically_normal();
    std::error_code ec;
    // Inside a cgroup namespace the process's own cgroup is the root of what it sees.
    if (!fs::is_directory(dir, ec) || path.find("..") != std::string::npos) dir = root;
    for (;;) {
      const auto limit = read_bytes(dir / limit_name);
      // cgroup v1 writes "no limit" as a huge page-aligned number.
      if (limit && *limit < (std::uint64_t{1} << 62)) {
        const std::uint64_t used = std::min(read_bytes(dir / used_name).value_or(0), *limit);
        if (f.cgroup_limit == 0 || *limit - used < least_room) {
          least_room = *limit - used;
          f.cgroup_limit = *limit;
          f.cgroup_used = used;
          f.cgroup_file = (dir / limit_name).string();
        }
      }
      if (dir == root || !dir.has_relative_path()) break;
      dir = dir.parent_path();
    }
  }
}

// VmSize from /proc/self/status in bytes (0 when unknown).
std::uint64_t mapped_memory() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmSize:") {
      std::uint64_t kb = 0;
      in >> kb;
      return kb * 1024;
    }
    in.ignore(1 << 20, '\n');
  }
  return 0;
}

}  // namespace

MemoryFacts memory_facts() {
  MemoryFacts f;
  f.available = available_memory();
  rlimit as{};
  if (getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY) {
    f.address_limit = static_cast<std::uint64_t>(as.rlim_cur);
    f.address_used = mapped_memory();
  }
  read_cgroup_limit(f);
  return f;
}

MemoryBudget memory_budget(const MemoryFacts& f) {
  MemoryBudget b;
  // Half of `room`, when that is the least so far (at least 1 byte: 0 would mean "unknown").
  auto consider = [&](std::uint64_t room, const std::string& why) {
    const std::uint64_t half = std::max<std::uint64_t>(room / 2, 1);
    if (b.bytes == 0 || half < b.bytes) {
      b.bytes = half;
      b.why = "half of the " + mib_text(room) + " " + why;
    }
  };
  if (f.available > 0) consider(f.available, "this machine has free");
  if (f.address_limit > 0)
    consider(f.address_limit - std::min(f.address_used, f.address_limit),
             "of address space this process has left under its limit of " + mib_text(f.address_limit) +
                 " (ulimit -v)");
  if (f.cgroup_limit > 0)
    consider(f.cgroup_limit - std::min(f.cgroup_used, f.cgroup_limit),
             "its cgroup leaves this process (" + f.cgroup_file + ": " + mib_text(f.cgroup_limit) + ", " +
                 mib_text(f.cgroup_used) + " in use)");
  return b;
}

MemoryBudget memory_budget() { return memory_budget(memory_facts()); }

double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double load_average() {
  double l[1] = {-1};
  return getloadavg(l, 1) == 1 ? l[0] : -1;
}

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

std::string mib_text(std::uint64_t bytes) { return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MiB"; }

}  // namespace cardan::io
