// What the machine and this process are doing: memory available, CPU time, load, peak memory.
// Benchmarks quote CPU time and the load average because the machines are shared.
#pragma once

#include <cstdint>
#include <string>

namespace cardan::io {

// MemAvailable from /proc/meminfo in bytes (0 when unknown).
std::uint64_t available_memory();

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
