// What the machine and this process are doing: memory available, CPU time, load, peak memory.
// Benchmarks quote CPU time and the load average because the machines are shared.
#pragma once

#include <cstdint>
#include <string>

namespace cardan::io {

// MemAvailable from /proc/meminfo in bytes (0 when unknown).
std::uint64_t available_memory();

// The memory figures the budget below is made of, in bytes (0: no such limit, or unknown).
struct MemoryFacts {
  std::uint64_t available = 0;       // MemAvailable
  std::uint64_t address_limit = 0;   // RLIMIT_AS (ulimit -v)
  std::uint64_t address_used = 0;    // VmSize: what this process maps already
  std::uint64_t cgroup_limit = 0;    // the tightest memory limit of this process's cgroup and its parents
  std::uint64_t cgroup_used = 0;     // that cgroup's use
  std::string cgroup_file;           // the limit's file (memory.max, or memory.limit_in_bytes of cgroup v1)
};

// The figures of this process, now.
MemoryFacts memory_facts();

// How much memory cardan may plan to use for what it keeps or allocates at once: half of the
// least of what the machine has free, what the address-space limit leaves this process, and
// what the cgroup's limit leaves it (the other half is room for everything else the run and the
// machine need). `why` completes "more than ...": "half of the 21697 MiB this machine has free".
struct MemoryBudget {
  std::uint64_t bytes = 0;           // 0: nothing known, refuse nothing
  std::string why;
};
MemoryBudget memory_budget(const MemoryFacts& facts);
MemoryBudget memory_budget();

// CPU time of the whole process so far (every thread), s.
double process_cpu_seconds();

// CPU time of the calling thread so far, s.
double thread_cpu_seconds();

// The 1-minute load average, or -1 when unknown.
double load_average();

// Peak resident memory of this process so far, MiB.
double peak_rss_mib();

// "N MiB" rounded up, for messages.
std::string mib_text(std::uint64_t bytes);

}  // namespace cardan::io
