// The time grids runs stop on, one function per kind, so every stage computes the same times
// the same way (the same doubles, to the bit: outputs that share a grid share its states).
#pragma once

#include <cstdint>
#include <vector>

namespace cardan {

// Two times closer than this (relative to their size, at least 1) are one stop of a run.
inline constexpr double kSameTime = 1e-12;

// Trajectory samples 0, dt, 2 dt, ..., the last <= t_end (t_end included when it is a multiple of
// dt to 1e-9 of dt).
std::vector<double> sample_times(double t_end, double dt);

// Frames t_start + i / fps for i = 0 .. count - 1.
std::vector<double> frame_times(double t_start, double fps, std::int64_t count);

// Strobe times (phase + n) T for n = first .. last - 1.
std::vector<double> strobe_times(double period, double phase, std::int64_t first, std::int64_t last);

// Times of `a` and `b` merged in order; times within kSameTime of one another are one (the first).
std::vector<double> merge_times(const std::vector<double>& a, const std::vector<double>& b);

// For each time of `grid`, its index in `merged` (a merge that contains it); throws when missing.
std::vector<std::size_t> locate_times(const std::vector<double>& merged, const std::vector<double>& grid);

// Whether two times are one stop.
bool same_time(double a, double b);

}  // namespace cardan
