// Axis scales, limits and ticks: round-number ticks (1-2-5 steps times a power of ten) for linear
// axes, decades (with 2 and 5 when the range is short) for log axes, and their labels in the
// label markup of text.hpp (U+2212 minus, 10^{k} powers).
#pragma once

#include <span>
#include <string>
#include <vector>

namespace cardan::plot {

enum class Scale { linear, log };

struct Tick {
  double value = 0;
  std::string label;   // markup; empty for minor ticks
  bool major = true;
};

// The round step (1, 2 or 5 times a power of ten) whose number of intervals over `span` is
// closest to `target` (by ratio).
double nice_step(double span, int target);

// Major ticks inside [lo, hi] (closed, with a tolerance of 1e-9 of the span) at multiples of a
// nice step, labelled with just enough decimals; about target_count of them. Log scale: powers of
// ten (and 2, 5 between them when the axis spans less than three decades) with minor ticks at
// 2..9 times the decades. Throws std::invalid_argument for a reversed, non-finite or (log) non-positive range.
std::vector<Tick> make_ticks(double lo, double hi, Scale scale, int target_count = 6);

// A tick value as text with `decimals` decimals (negative: that many trailing zeros allowed),
// using U+2212 for minus and "a×10^{k}" for very large or very small magnitudes.
std::string format_tick(double value, double step);

// Data limits: [min, max] of the finite values (and > 0 for log), widened by `pad` of the span on
// each side (log: in decades); a zero span becomes +-0.5 (linear) or x/2..2x (log). No finite
// values gives [0, 1] (log [1, 10]).
struct Limits {
  double lo = 0, hi = 1;
};
Limits data_limits(std::span<const double> values, Scale scale, double pad = 0.04);

// Union of two limit pairs.
Limits merge(Limits a, Limits b);

}  // namespace cardan::plot
