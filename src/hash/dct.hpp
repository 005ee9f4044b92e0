// The unnormalised DCT-II of scipy.fftpack.dct (type 2, norm None), bit for bit, for power-of-two
// lengths: X[k] = 2 sum_n x[n] cos(pi k (2n + 1) / (2N)).
#pragma once

#include <cstddef>
#include <vector>

namespace cardan::hash {

// One DCT-II plan of length N (a power of two >= 4); not thread-safe (it owns a work buffer).
class Dct2 {
 public:
  explicit Dct2(std::size_t n);
  // Transforms c[0..N) in place.
  void operator()(double* c) const;

 private:
  void backward_rfft(double* c) const;

  std::size_t n_;
  std::vector<std::size_t> factors_;
  std::vector<std::vector<double>> twiddles_;
  std::vector<double> cos_;
  mutable std::vector<double> work_;
};

// dct(dct(a, axis=0), axis=1) of a row-major rows x cols array, in place (imagehash.phash).
void dct2_axis0_then_axis1(std::vector<double>& a, std::size_t rows, std::size_t cols);

}  // namespace cardan::hash
