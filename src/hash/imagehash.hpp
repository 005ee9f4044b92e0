// Perceptual hashes bit for bit as Python's imagehash 4.3 computes them with Pillow 9.4, numpy and
// scipy: average_hash, dhash and phash of the "L" (luma) image, printed as str(hash).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hash/pillow.hpp"

namespace cardan::hash {

// A hash as imagehash stores it: a row-major boolean array, hash_size x hash_size.
struct BitHash {
  int size = 0;                 // hash_size
  std::vector<bool> bits;       // size * size, row-major
};

// imagehash.average_hash(image, hash_size): resize to size x size, bits = pixel > mean.
BitHash average_hash(const Gray8& luma, int hash_size = 8);

// imagehash.dhash(image, hash_size): resize to (size+1) x size, bits = right > left neighbour.
BitHash dhash(const Gray8& luma, int hash_size = 8);

// imagehash.phash(image, hash_size, highfreq_factor=4): resize to 4size x 4size, 2-D DCT-II,
// bits = low size x size block > its median.
BitHash phash(const Gray8& luma, int hash_size = 8);

// str(ImageHash): the bits as one binary number, in hex, zero-padded to ceil(bits / 4) digits.
std::string to_hex(const BitHash& hash);

// The number of differing bits between two hex hashes of the same length (ImageHash.__sub__);
// throws std::invalid_argument for different lengths or non-hex characters.
int hamming_distance(const std::string& hex_a, const std::string& hex_b);

}  // namespace cardan::hash
