// Pillow 9.4 src/libImaging/Convert.c (rgb2l, i2l) and Resample.c (ImagingResampleInner with the
// LANCZOS filter, 8 bits per channel), followed operation by operation.
//
// Resampling is separable: a horizontal pass into an 8-bit intermediate image (clipped), then a
// vertical pass. A pass is skipped when that dimension keeps its size. For output pixel xx of a
// pass from inSize to outSize, with scale = inSize / outSize and filterscale = max(scale, 1):
//   center = (xx + 0.5) scale, support = 3 filterscale,
//   taps x in [int(center - support + 0.5), int(center + support + 0.5)) clamped to the input,
//   w(x) = lanczos((x - center + 0.5) / filterscale), normalised to sum 1,
//   then fixed point: k = round-half-away(w * 2^22); out = clip8((2^21 + sum in * k) >> 22).
// lanczos(t) = sinc(t) sinc(t / 3) on [-3, 3), sinc(t) = sin(pi t) / (pi t).
// Only rows that the vertical pass reads are resampled horizontally (as Pillow does); this
// changes no value. Checked against Pillow's published resample test data and, bit for bit,
// against the installed Pillow 9.4 (tests/hash). Pillow is under the HPND licence:
// Copyright (c) 1997-2011 Secret Labs AB, (c) 1995-2011 Fredrik Lundh, (c) 2010-2023 Jeffrey A.
// Clark (Alex) and contributors.
#include "hash/pillow.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cardan::hash {
namespace {

constexpr int kPrecisionBits = 32 - 8 - 2;
constexpr double kPi = 3.14159265358979323846;  // M_PI

double sinc(double x) {
  if (x == 0.0) return 1.0;
  x = x * kPi;
  return std::sin(x) / x;
}

double lanczos(double x) {
  if (-3.0 <= x && x < 3.0) return sinc(x) * sinc(x / 3);
  return 0.0;
}

std::uint8_t clip8(int in) {
  int v = in >> kPrecisionBits;
  return v < 0 ? 0 : v > 255 ? 255 : std::uint8_t(v);
}

// Per-output-pixel tap ranges and fixed-point weights for one pass (precompute_coeffs +
// normalize_coeffs_8bpc).
struct Coeffs {
  int ksize = 0;
  std::vector<int> xmin, count;
  std::vector<int> k;  // count[xx] weights at k[xx * ksize]
};

Coeffs precompute(int in_size, int out_size) {
  const float in0 = 0.0f, in1 = float(in_size);
  double scale = double(in1 - in0) / out_size;
  double filterscale = scale < 1.0 ? 1.0 : scale;
  double support = 3.0 * filterscale;
  Coeffs c;
  c.ksize = int(std::ceil(support)) * 2 + 1;
  c.xmin.resize(out_size);
  c.count.resize(out_size);
  c.k.assign(std::size_t(out_size) * c.ksize, 0);
  std::vector<double> w(c.ksize);
  for (int xx = 0; xx < out_size; ++xx) {
    double center = in0 + (xx + 0.5) * scale;
    double ww = 0.0;
    double ss = 1.0 / filterscale;
    int xmin = int(center - support + 0.5);
    if (xmin < 0) xmin = 0;
    int xmax = int(center + support + 0.5);
    if (xmax > in_size) xmax = in_size;
    xmax -= xmin;
    for (int x = 0; x < xmax; ++x) {
      double v = lanczos((x + xmin - center + 0.5) * ss);
      w[x] = v;
      ww += v;
    }
    for (int x = 0; x < xmax; ++x) {
      if (ww != 0.0) w[x] /= ww;
    }
    for (int x = 0; x < xmax; ++x) {
      double v = w[x];
      c.k[std::size_t(xx) * c.ksize + x] =
          v < 0 ? int(-0.5 + v * (1 << kPrecisionBits)) : int(0.5 + v * (1 << kPrecisionBits));
    }
    c.xmin[xx] = xmin;
    c.count[xx] = xmax;
  }
  return c;
}

}  // namespace

Gray8 luma_from_rgba8(const image::Rgba8& image) {
  Gray8 out;
  out.width = image.width;
  out.height = image.height;
  out.pixels.resize(std::size_t(image.width) * image.height);
  const std::uint8_t* p = image.pixels.data();
  for (std::size_t i = 0; i < out.pixels.size(); ++i, p += 4) {
    out.pixels[i] = std::uint8_t((p[0] * 19595u + p[1] * 38470u + p[2] * 7471u + 0x8000u) >> 16);
  }
  return out;
}

Gray8 luma_from_gray16(const image::Gray16& image) {
  Gray8 out;
  out.width = image.width;
  out.height = image.height;
  out.pixels.resize(image.pixels.size());
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    out.pixels[i] = std::uint8_t(image.pixels[i] >= 255 ? 255 : image.pixels[i]);
  }
  return out;
}

Gray8 resize_lanczos(const Gray8& in, int width, int height) {
  if (width < 1 || height < 1) throw std::invalid_argument("resize: height and width must be > 0");
  if (in.width < 1 || in.height < 1) throw std::invalid_argument("resize: empty image");
  const bool need_horizontal = width != in.width;
  const bool need_vertical = height != in.height;
  if (!need_horizontal && !need_vertical) return in;

  Coeffs vert = precompute(in.height, height);
  // Rows the vertical pass reads.
  const int ybox_first = vert.xmin[0];
  const int ybox_last = vert.xmin[height - 1] + vert.count[height - 1];

  Gray8 temp;
  const Gray8* src = &in;
  int row_offset = 0;  // first source row of `src` in input coordinates
  if (need_horizontal) {
    Coeffs horiz = precompute(in.width, width);
    temp.width = width;
    temp.height = ybox_last - ybox_first;
    temp.pixels.resize(std::size_t(temp.width) * temp.height);
    for (int yy = 0; yy < temp.height; ++yy) {
      const std::uint8_t* row = in.pixels.data() + std::size_t(yy + ybox_first) * in.width;
      std::uint8_t* out = temp.pixels.data() + std::size_t(yy) * width;
      for (int xx = 0; xx < width; ++xx) {
        const int* k = horiz.k.data() + std::size_t(xx) * horiz.ksize;
        const std::uint8_t* s = row + horiz.xmin[xx];
        int ss0 = 1 << (kPrecisionBits - 1);
        for (int x = 0, n = horiz.count[xx]; x < n; ++x) ss0 += s[x] * k[x];
        out[xx] = clip8(ss0);
      }
    }
    src = &temp;
    row_offset = ybox_first;
  }
  if (!need_vertical) return temp;

  Gray8 out;
  out.width = src->width;
  out.height = height;
  out.pixels.resize(std::size_t(out.width) * height);
  std::vector<int> acc(std::size_t(out.width));
  for (int yy = 0; yy < height; ++yy) {
    const int* k = vert.k.data() + std::size_t(yy) * vert.ksize;
    const int ymin = vert.xmin[yy] - row_offset;
    std::fill(acc.begin(), acc.end(), 1 << (kPrecisionBits - 1));
    // Row by row for cache-friendly access; integer sums are order-independent.
    for (int y = 0, n = vert.count[yy]; y < n; ++y) {
      const std::uint8_t* row = src->pixels.data() + std::size_t(ymin + y) * src->width;
      const int ky = k[y];
      for (int xx = 0; xx < out.width; ++xx) acc[xx] += row[xx] * ky;
    }
    std::uint8_t* o = out.pixels.data() + std::size_t(yy) * out.width;
    for (int xx = 0; xx < out.width; ++xx) o[xx] = clip8(acc[xx]);
  }
  return out;
}

}  // namespace cardan::hash
