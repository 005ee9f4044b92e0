#include "output/basin_data.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <string>

#include "io/format.hpp"

namespace cardan::output {

namespace {

// How the legend names a kind.
std::string kind_text(basins::AttractorKind k) {
  switch (k) {
    case basins::AttractorKind::fixed_point: return "rest";
    case basins::AttractorKind::periodic: return "periodic";
    case basins::AttractorKind::quasi_periodic: return "quasi-periodic";
    case basins::AttractorKind::chaotic: return "chaotic";
    case basins::AttractorKind::unsettled: return "unsettled";
  }
  return "";
}

// The state column a start key sets (initial.phi[i] -> phi_{i+1}, ...), or -1.
int column_of_key(const std::string& key, std::size_t links) {
  for (const char* name : {"phi", "theta", "dphi", "dtheta"}) {
    const std::string prefix = std::string("initial.") + name + "[";
    if (!key.starts_with(prefix) || key.size() <= prefix.size() + 1 || key.back() != ']') continue;
    const std::string index = key.substr(prefix.size(), key.size() - prefix.size() - 1);
    if (index == "*") return -1;
    return state_column_index(name + std::to_string(std::stoi(index) + 1), links);
  }
  return -1;
}

// The points of an attractor that stand for it when frames are matched: a periodic one's orbit,
// a non-periodic one's sample (its point alone when read from a file, which keeps no sample).
std::vector<double> match_points(const basins::Attractor& a) {
  return a.points.empty() ? a.point : a.points;
}

// Kinds that may be one attractor seen in two frames: the same kind, or either finite-time
// verdict of a non-periodic one (chaotic and quasi-periodic are matched alike, catalogue.hpp).
bool same_class(basins::AttractorKind a, basins::AttractorKind b) {
  using K = basins::AttractorKind;
  const auto wandering = [](K k) { return k == K::chaotic || k == K::quasi_periodic; };
  return a == b || (wandering(a) && wandering(b));
}

}  // namespace

basins::BasinSettings basin_settings(const BasinFigureSpec& k) {
  basins::BasinSettings s;
  if (k.transient) s.settle.transient = *k.transient;
  if (k.periods) s.settle.periods = *k.periods;
  if (k.window) s.settle.window = *k.window;
  if (k.indicator_periods) s.settle.indicator_periods = *k.indicator_periods;
  if (k.max_period) s.settle.max_period = static_cast<int>(*k.max_period);
  if (k.cycles) s.settle.cycles = static_cast<int>(*k.cycles);
  if (k.tol) s.settle.tol = *k.tol;
  if (k.match_tol) s.match_tol = *k.match_tol;
  return s;
}

plot::BasinData basin_data(const SceneSpec& spec, const basins::BasinResult& r, const std::vector<std::size_t>& slots) {
  const ScanSpec& scan = *spec.scan;
  plot::BasinData d;
  d.x_key = scan.x.key;
  d.y_key = scan.y.key;
  d.x_values = scan.x.values;
  d.y_values = scan.y.values;
  for (const basins::Start& s : r.cells) d.labels.push_back(s.label);
  for (const basins::Attractor& a : r.attractors) {
    const auto [S, err] = basins::fraction_of(r.cell_counts[static_cast<std::size_t>(a.id)], r.cells.size());
    char text[160];
    std::snprintf(text, sizeof text, "%d %s%s: %.1f%% \xC2\xB1 %.1f%%", a.id, kind_text(a.kind).c_str(),
                  a.period > 1 ? (", m = " + std::to_string(a.period)).c_str() : "", 100 * S, 100 * err);
    plot::BasinData::Entry e;
    e.text = text;
    e.slot = slots.empty() ? static_cast<std::size_t>(a.id) : slots[static_cast<std::size_t>(a.id)];
    e.unsettled = a.kind == basins::AttractorKind::unsettled;
    d.entries.push_back(std::move(e));
  }
  const std::size_t links = spec.model.links.size();
  const int jx = column_of_key(scan.x.key, links), jy = column_of_key(scan.y.key, links);
  if (jx >= 0 && jy >= 0)
    for (const basins::Attractor& a : r.attractors) {
      if (a.period == 0) continue;
      for (std::size_t k = 0; k < a.orbit_points(); ++k) {
        d.orbit_x.push_back(a.orbit_point(k)[static_cast<std::size_t>(jx)]);
        d.orbit_y.push_back(a.orbit_point(k)[static_cast<std::size_t>(jy)]);
      }
    }
  // "at rest" only when no rate is set, by the scene or by a scan axis.
  const auto zero = [](const std::vector<double>& v) { return std::all_of(v.begin(), v.end(), [](double x) { return x == 0; }); };
  const auto rate = [](const std::string& key) { return key.rfind("initial.d", 0) == 0; };
  const bool at_rest = zero(spec.initial.dphi) && zero(spec.initial.dtheta) && !rate(scan.x.key) && !rate(scan.y.key);
  d.title = "Basins: " + std::to_string(r.cells.size()) + " starts" + (at_rest ? " at rest" : "") + ", \\omega = " +
            format_number(spec.model.omega) + " rad/s";
  return d;
}

std::vector<std::size_t> SlotTracker::next(const basins::BasinResult& frame, const basins::StateMetric& metric) {
  const std::size_t n = frame.attractors.size();
  std::vector<std::size_t> slots(n);
  std::vector<bool> placed(n, false), taken(known_.size(), false);
  // Pairs (distance, attractor, known) of like kind and period, nearest first, taken greedily.
  struct Pair {
    double d;
    std::size_t a, k;
  };
  std::vector<Pair> pairs;
  for (std::size_t a = 0; a < n; ++a) {
    const basins::Attractor& at = frame.attractors[a];
    const std::vector<double> mine = match_points(at);
    for (std::size_t k = 0; k < known_.size(); ++k) {
      const Known& kn = known_[k];
      if (at.kind == basins::AttractorKind::unsettled) {   // one entry for every start that did not settle
        if (kn.kind == at.kind) pairs.push_back({0.0, a, k});
        continue;
      }
      if (!same_class(kn.kind, at.kind) || kn.period != at.period || kn.width != at.width || at.width == 0) continue;
      double best = std::numeric_limits<double>::infinity();
      const std::size_t w = static_cast<std::size_t>(at.width);
      for (std::size_t i = 0; i + w <= mine.size(); i += w)
        for (std::size_t j = 0; j + w <= kn.points.size(); j += w)
          best = std::min(best, metric.distance({mine.data() + i, w}, {kn.points.data() + j, w}));
      if (best <= reach_) pairs.push_back({best, a, k});
    }
  }
  std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) { return x.d < y.d; });
  std::vector<bool> used_slot;
  auto use = [&](std::size_t s) {
    if (used_slot.size() <= s) used_slot.resize(s + 1, false);
    used_slot[s] = true;
  };
  for (const Pair& p : pairs) {
    if (placed[p.a] || taken[p.k]) continue;
    placed[p.a] = taken[p.k] = true;
    slots[p.a] = known_[p.k].slot;
    use(slots[p.a]);
  }
  for (std::size_t a = 0; a < n; ++a) {
    if (placed[a]) continue;
    std::size_t s = 0;
    while (s < used_slot.size() && used_slot[s]) ++s;
    slots[a] = s;
    use(s);
  }
  known_.clear();
  for (std::size_t a = 0; a < n; ++a) {
    const basins::Attractor& at = frame.attractors[a];
    known_.push_back({at.kind, at.period, match_points(at), at.width, slots[a]});
  }
  return slots;
}

}  // namespace cardan::output
