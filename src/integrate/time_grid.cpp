#include "integrate/time_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cardan {

bool same_time(double a, double b) { return std::abs(a - b) <= kSameTime * std::max({1.0, std::abs(a), std::abs(b)}); }

std::vector<double> sample_times(double t_end, double dt) {
  if (!(dt > 0) || !(t_end >= 0)) throw std::invalid_argument("sample times need sample_dt > 0 and t_end >= 0");
  const auto n = static_cast<std::int64_t>(std::floor(t_end / dt + 1e-9));
  std::vector<double> times(static_cast<std::size_t>(n + 1));
  for (std::int64_t i = 0; i <= n; ++i) times[static_cast<std::size_t>(i)] = static_cast<double>(i) * dt;
  return times;
}

std::vector<double> frame_times(double t_start, double fps, std::int64_t count) {
  std::vector<double> times(static_cast<std::size_t>(std::max<std::int64_t>(count, 0)));
  for (std::int64_t i = 0; i < count; ++i) times[static_cast<std::size_t>(i)] = t_start + static_cast<double>(i) / fps;
  return times;
}

std::vector<double> strobe_times(double period, double phase, std::int64_t first, std::int64_t last) {
  std::vector<double> times;
  times.reserve(static_cast<std::size_t>(std::max<std::int64_t>(last - first, 0)));
  for (std::int64_t n = first; n < last; ++n) times.push_back((phase + static_cast<double>(n)) * period);
  return times;
}

std::vector<double> merge_times(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> all;
  all.reserve(a.size() + b.size());
  std::merge(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(all));
  std::vector<double> out;
  out.reserve(all.size());
  for (double t : all)
    if (out.empty() || !same_time(out.back(), t)) out.push_back(t);
  return out;
}

std::vector<std::size_t> locate_times(const std::vector<double>& merged, const std::vector<double>& grid) {
  std::vector<std::size_t> at(grid.size());
  std::size_t j = 0;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    // merged is ascending; the stop of grid[i] is the first one not below it by more than kSameTime.
    while (j < merged.size() && merged[j] < grid[i] && !same_time(merged[j], grid[i])) ++j;
    if (j == merged.size() || !same_time(merged[j], grid[i]))
      throw std::logic_error("locate_times: time " + std::to_string(grid[i]) + " is not a stop of the run");
    at[i] = j;
  }
  return at;
}

}  // namespace cardan
