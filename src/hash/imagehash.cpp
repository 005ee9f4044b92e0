// imagehash 4.3 (Johannes Buchner, BSD-2-Clause) average_hash, dhash and phash, translated.
//
// Each starts from image.convert("L") (done once by the caller: the conversion does not depend on
// the hash) and Pillow's LANCZOS resize. average_hash compares each pixel with numpy.mean, a
// float64 sum / n that is exact for these sizes. phash takes
// scipy.fftpack.dct(scipy.fftpack.dct(pixels, axis=0), axis=1) in float64 and numpy.median of
// the low block: for an even count, (a + b) / 2 of the two middle values, in float64.
#include "hash/imagehash.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>

#include "hash/dct.hpp"

namespace cardan::hash {
namespace {

void check_size(int hash_size) {
  if (hash_size < 2) throw std::invalid_argument("hash_size must be at least 2");
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

BitHash average_hash(const Gray8& luma, int hash_size) {
  check_size(hash_size);
  Gray8 small = resize_lanczos(luma, hash_size, hash_size);
  std::uint64_t sum = 0;
  for (std::uint8_t p : small.pixels) sum += p;
  const double mean = double(sum) / double(small.pixels.size());
  BitHash h{hash_size, std::vector<bool>(small.pixels.size())};
  for (std::size_t i = 0; i < small.pixels.size(); ++i) h.bits[i] = double(small.pixels[i]) > mean;
  return h;
}

BitHash dhash(const Gray8& luma, int hash_size) {
  check_size(hash_size);
  Gray8 small = resize_lanczos(luma, hash_size + 1, hash_size);
  BitHash h{hash_size, std::vector<bool>(std::size_t(hash_size) * hash_size)};
  for (int y = 0; y < hash_size; ++y) {
    const std::uint8_t* row = small.pixels.data() + std::size_t(y) * (hash_size + 1);
    for (int x = 0; x < hash_size; ++x) h.bits[std::size_t(y) * hash_size + x] = row[x + 1] > row[x];
  }
  return h;
}

BitHash phash(const Gray8& luma, int hash_size) {
  check_size(hash_size);
  const int img_size = hash_size * 4;
  Gray8 small = resize_lanczos(luma, img_size, img_size);
  std::vector<double> a(small.pixels.begin(), small.pixels.end());
  dct2_axis0_then_axis1(a, std::size_t(img_size), std::size_t(img_size));
  std::vector<double> low;
  low.reserve(std::size_t(hash_size) * hash_size);
  for (int y = 0; y < hash_size; ++y)
    for (int x = 0; x < hash_size; ++x) low.push_back(a[std::size_t(y) * img_size + x]);
  std::vector<double> sorted = low;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  const double median = n % 2 == 1 ? sorted[n / 2] : (sorted[n / 2 - 1] + sorted[n / 2]) / 2.0;
  BitHash h{hash_size, std::vector<bool>(n)};
  for (std::size_t i = 0; i < n; ++i) h.bits[i] = low[i] > median;
  return h;
}

std::string to_hex(const BitHash& hash) {
  static const char* digits = "0123456789abcdef";
  const std::size_t n = hash.bits.size();
  const std::size_t width = (n + 3) / 4;
  const std::size_t pad = width * 4 - n;  // leading zero bits of the number
  std::string out;
  out.reserve(width);
  for (std::size_t d = 0; d < width; ++d) {
    int v = 0;
    for (std::size_t b = 0; b < 4; ++b) {
      std::size_t bit = d * 4 + b;  // position in the padded bit string
      v = v << 1 | (bit >= pad && hash.bits[bit - pad] ? 1 : 0);
    }
    out += digits[v];
  }
  return out;
}

int hamming_distance(const std::string& hex_a, const std::string& hex_b) {
  if (hex_a.size() != hex_b.size()) {
    throw std::invalid_argument("hashes of different lengths: '" + hex_a + "' and '" + hex_b + "'");
  }
  int distance = 0;
  for (std::size_t i = 0; i < hex_a.size(); ++i) {
    int a = hex_value(hex_a[i]), b = hex_value(hex_b[i]);
    if (a < 0 || b < 0) {
      throw std::invalid_argument("not a hex hash: '" + (a < 0 ? hex_a : hex_b) + "'");
    }
    distance += std::popcount(unsigned(a ^ b));
  }
  return distance;
}

}  // namespace cardan::hash
