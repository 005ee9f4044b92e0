// Median cut (Heckbert 1982) on a 5-bit-per-channel histogram, and ordered dithering.
//
// Palette: every pixel of the frame falls into one of 32^3 cells; a cell keeps its pixel count
// and the sum of its exact colours. Starting from one box holding every occupied cell, the box
// with the largest squared error sum_i n_i |c_i - mean|^2 (c_i a cell's mean colour, n_i its
// count) is cut in two, across its channel of largest variance, at the count-weighted median,
// until there are 255 boxes or no box has two cells. Each box's colour is the rounded mean of
// its pixels, so a frame with at most 255 flat colours (one per cell) gets them exactly.
//
// Mapping: the 8x8 Bayer threshold b(x, y) in 0..63 adds ((b + 1/2) / 64 - 1/2) * kDither to all
// three channels (the same offset, so the dither adds no colour noise), then the nearest entry
// by squared RGB distance is looked up per 6-bit cell (64^3 cells, filled on first use). The
// pattern depends only on the pixel's place, so a still area maps the same in every frame.
#include "video/palette.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cardan::video {
namespace {

// Peak-to-peak size of the dither in 8-bit levels: about the gap between neighbouring palette
// colours along a smooth gradient, enough to break its bands into a fine pattern.
constexpr int kDither = 12;

constexpr int kBayer8[8][8] = {
    {0, 32, 8, 40, 2, 34, 10, 42},   {48, 16, 56, 24, 50, 18, 58, 26},
    {12, 44, 4, 36, 14, 46, 6, 38},  {60, 28, 52, 20, 62, 30, 54, 22},
    {3, 35, 11, 43, 1, 33, 9, 41},   {51, 19, 59, 27, 49, 17, 57, 25},
    {15, 47, 7, 39, 13, 45, 5, 37},  {63, 31, 55, 23, 61, 29, 53, 21}};

struct Cell {
  std::uint32_t count = 0;
  std::uint64_t sum[3] = {0, 0, 0};
  double mean(int c) const { return double(sum[c]) / count; }
};

struct Box {
  std::size_t begin = 0, end = 0;   // cells [begin, end) of the sorted cell list
  double error = 0;                 // sum n_i |c_i - mean|^2
  int axis = 0;                     // channel of largest variance
};

// Fills in a box's squared error and the channel to cut.
void measure(Box& box, const std::vector<Cell>& cells) {
  double n = 0, s[3] = {0, 0, 0};
  for (std::size_t i = box.begin; i < box.end; ++i) {
    n += cells[i].count;
    for (int c = 0; c < 3; ++c) s[c] += double(cells[i].sum[c]);
  }
  double var[3] = {0, 0, 0};
  for (std::size_t i = box.begin; i < box.end; ++i)
    for (int c = 0; c < 3; ++c) {
      const double d = cells[i].mean(c) - s[c] / n;
      var[c] += cells[i].count * d * d;
    }
  box.error = var[0] + var[1] + var[2];
  box.axis = int(std::max_element(var, var + 3) - var);
}

}  // namespace

// Median cut of the frame's colours into at most kColours entries.
Palette Palette::from_frame(const std::uint8_t* rgba, int width, int height, std::ptrdiff_t stride) {
  std::vector<Cell> grid(1 << 15);
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* p = rgba + y * stride;
    for (int x = 0; x < width; ++x, p += 4) {
      Cell& cell = grid[(p[0] >> 3) << 10 | (p[1] >> 3) << 5 | (p[2] >> 3)];
      ++cell.count;
      for (int c = 0; c < 3; ++c) cell.sum[c] += p[c];
    }
  }
  std::vector<Cell> cells;
  for (const Cell& cell : grid)
    if (cell.count > 0) cells.push_back(cell);

  std::vector<Box> boxes(1);
  boxes[0].end = cells.size();
  measure(boxes[0], cells);
  while (int(boxes.size()) < kColours) {
    Box* worst = nullptr;
    for (Box& box : boxes)
      if (box.end - box.begin > 1 && box.error > 0 && (worst == nullptr || box.error > worst->error)) worst = &box;
    if (worst == nullptr) break;
    const int axis = worst->axis;
    std::sort(cells.begin() + worst->begin, cells.begin() + worst->end, [axis](const Cell& a, const Cell& b) {
      const double ma = a.mean(axis), mb = b.mean(axis);
      if (ma != mb) return ma < mb;
      return std::lexicographical_compare(a.sum, a.sum + 3, b.sum, b.sum + 3);
    });
    std::uint64_t total = 0, below = 0;
    for (std::size_t i = worst->begin; i < worst->end; ++i) total += cells[i].count;
    std::size_t cut = worst->begin + 1;
    for (std::size_t i = worst->begin; i + 1 < worst->end; ++i) {
      below += cells[i].count;
      cut = i + 1;
      if (2 * below >= total) break;
    }
    Box upper = *worst;
    upper.begin = cut;
    worst->end = cut;
    measure(*worst, cells);
    measure(upper, cells);
    boxes.push_back(upper);
  }

  Palette palette;
  palette.size_ = int(boxes.size());
  for (int i = 0; i < palette.size_; ++i) {
    std::uint64_t n = 0, s[3] = {0, 0, 0};
    for (std::size_t j = boxes[i].begin; j < boxes[i].end; ++j) {
      n += cells[j].count;
      for (int c = 0; c < 3; ++c) s[c] += cells[j].sum[c];
    }
    std::uint32_t rgb = 0;
    for (int c = 0; c < 3; ++c) rgb = rgb << 8 | std::uint32_t((2 * s[c] + n) / (2 * n));
    palette.argb_[i] = 0xff000000u | rgb;
  }
  palette.argb_[kTransparent] = 0;   // for the encoder's unchanged-pixel optimisation
  palette.cache_.assign(1 << 18, std::uint8_t(kTransparent));
  return palette;
}

// The entry nearest to the centre of a 6-bit RGB cell (compared at twice the scale, in integers).
std::uint8_t Palette::nearest(int cell) {
  std::uint8_t& known = cache_[cell];
  if (known != kTransparent) return known;
  const int target[3] = {8 * (cell >> 12) + 3, 8 * ((cell >> 6) & 63) + 3, 8 * (cell & 63) + 3};
  int best = 0;
  long best_d = std::numeric_limits<long>::max();
  for (int i = 0; i < size_; ++i) {
    long d = 0;
    for (int c = 0; c < 3; ++c) {
      const long e = 2 * long((argb_[i] >> (16 - 8 * c)) & 0xff) - target[c];
      d += e * e;
    }
    if (d < best_d) best_d = d, best = i;
  }
  known = std::uint8_t(best);
  return known;
}

void Palette::map_row(const std::uint8_t* rgba, int width, int y, std::uint8_t* out) {
  int offset[8];
  for (int x = 0; x < 8; ++x)
    offset[x] = int(std::lround(((kBayer8[y & 7][x] + 0.5) / 64.0 - 0.5) * kDither));
  for (int x = 0; x < width; ++x, rgba += 4) {
    const int d = offset[x & 7];
    const int r = std::clamp(rgba[0] + d, 0, 255), g = std::clamp(rgba[1] + d, 0, 255),
              b = std::clamp(rgba[2] + d, 0, 255);
    out[x] = nearest((r >> 2) << 12 | (g >> 2) << 6 | (b >> 2));
  }
}

}  // namespace cardan::video
