// Pixel comparison (compare.hpp). For images of equal size, with a_c(p) and b_c(p) the channel c
// of pixel p of the new and the baseline image:
//   differing = #{ p : a_c(p) != b_c(p) for some c },   fraction = differing / (width * height),
//   max_diff  = max over p, c of |a_c(p) - b_c(p)|,
// and the output passes when fraction <= tolerance.fraction and max_diff <= tolerance.channel.
// Both limits are needed: the fraction alone lets one pixel jump from black to white, the channel
// limit alone lets the whole image drift by a level.
#include "hash/compare.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "io/sha256.hpp"

namespace cardan::hash {

double PixelDiff::fraction() const {
  return pixels == 0 ? 0.0 : static_cast<double>(differing) / static_cast<double>(pixels);
}

PixelDiff diff_pixels(const image::Rgba8& fresh, const image::Rgba8& baseline) {
  PixelDiff d;
  d.width = fresh.width;
  d.height = fresh.height;
  d.baseline_width = baseline.width;
  d.baseline_height = baseline.height;
  if (!d.same_size()) return d;
  d.pixels = std::uint64_t(fresh.width) * std::uint64_t(fresh.height);
  const std::uint8_t* a = fresh.pixels.data();
  const std::uint8_t* b = baseline.pixels.data();
  for (std::uint64_t p = 0; p < d.pixels; ++p, a += 4, b += 4) {
    bool differs = false;
    for (int c = 0; c < 4; ++c) {
      const int diff = std::abs(int(a[c]) - int(b[c]));
      if (diff == 0) continue;
      differs = true;
      if (diff > d.max_diff) {
        d.max_diff = diff;
        d.max_x = int(p % std::uint64_t(fresh.width));
        d.max_y = int(p / std::uint64_t(fresh.width));
        d.max_channel = c;
        d.max_new = a[c];
        d.max_baseline = b[c];
      }
    }
    d.differing += differs;
  }
  return d;
}

std::string pixel_summary(const PixelDiff& diff, const PixelTolerance& tolerance) {
  char buf[320];
  int n = std::snprintf(buf, sizeof buf, "%llu of %llu pixels differ (%.3g%%, tolerance %g%%), max channel difference %d",
                        static_cast<unsigned long long>(diff.differing), static_cast<unsigned long long>(diff.pixels),
                        100.0 * diff.fraction(), 100.0 * tolerance.fraction, diff.max_diff);
  if (diff.max_channel >= 0)
    n += std::snprintf(buf + n, sizeof buf - n, " (%c at x %d, y %d: %d vs %d; tolerance %d)", "RGBA"[diff.max_channel],
                       diff.max_x, diff.max_y, diff.max_new, diff.max_baseline, tolerance.channel);
  else
    std::snprintf(buf + n, sizeof buf - n, " (tolerance %d)", tolerance.channel);
  return buf;
}

bool within(const PixelDiff& diff, const PixelTolerance& tolerance) {
  return diff.same_size() && diff.fraction() <= tolerance.fraction && diff.max_diff <= tolerance.channel;
}

std::string OutputCheck::name() const {
  if (verdict == Verdict::pass && basis == Basis::pixels) return "pass (pixels)";
  return verdict_name(verdict);
}

bool pixels_can_decide(const Comparison& by_hash) {
  return by_hash.verdict == Verdict::near || by_hash.verdict == Verdict::fail;
}

OutputCheck judge_output(const Comparison& by_hash, const LibraryEntry* entry, const image::Rgba8* fresh,
                         const image::Rgba8* baseline, const PixelTolerance& tolerance) {
  OutputCheck out;
  out.hash = by_hash;
  out.verdict = by_hash.verdict;
  if (by_hash.verdict == Verdict::pass) {
    out.basis = Basis::sha256;
    return out;
  }
  if (!pixels_can_decide(by_hash)) return out;  // unlisted or missing
  if (!baseline || !fresh || !entry) {
    out.basis = Basis::phash;
    return out;
  }
  out.baseline_image = true;
  out.diff = diff_pixels(*fresh, *baseline);
  out.verdict = Verdict::fail;
  // A baseline image the library does not accept (left from an older bless) must not decide.
  const std::string sha = io::sha256_hex(baseline->pixels.data(), baseline->pixels.size());
  if (std::none_of(entry->accepted.begin(), entry->accepted.end(), [&](const Accepted& a) { return a.sha256 == sha; })) {
    out.basis = Basis::stale_baseline;
    return out;
  }
  if (!out.diff.same_size()) {
    out.basis = Basis::size;
    return out;
  }
  out.basis = Basis::pixels;
  if (within(out.diff, tolerance)) out.verdict = Verdict::pass;
  return out;
}

image::Rgba8 difference_image(const image::Rgba8& fresh, const image::Rgba8& baseline) {
  const int w = std::max(fresh.width, baseline.width), h = std::max(fresh.height, baseline.height);
  image::Rgba8 out;
  out.width = w;
  out.height = h;
  out.pixels.resize(std::size_t(w) * h * 4);
  const auto at = [](const image::Rgba8& im, int x, int y) {
    return im.pixels.data() + (std::size_t(y) * im.width + x) * 4;
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool in_f = x < fresh.width && y < fresh.height, in_b = x < baseline.width && y < baseline.height;
      std::uint8_t px[4] = {255, 0, 255, 255};
      if (in_f && in_b) {
        const std::uint8_t *a = at(fresh, x, y), *b = at(baseline, x, y);
        int d = 0;
        for (int c = 0; c < 4; ++c) d = std::max(d, std::abs(int(a[c]) - int(b[c])));
        if (d == 0) {
          const int luma = (b[0] * 19595 + b[1] * 38470 + b[2] * 7471 + 0x8000) >> 16;
          px[0] = px[1] = px[2] = std::uint8_t(luma / 4);
        } else {
          px[0] = std::uint8_t(std::min(255, 96 + 8 * d));
          px[1] = px[2] = 0;
        }
      } else if (!in_f && !in_b) {
        px[0] = px[1] = px[2] = 128;
      }
      std::copy(px, px + 4, out.pixels.data() + (std::size_t(y) * w + x) * 4);
    }
  return out;
}

}  // namespace cardan::hash
