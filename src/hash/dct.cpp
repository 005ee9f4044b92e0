// Unnormalised DCT-II, X[k] = 2 sum_n x[n] cos(pi k (2n+1) / (2N)), computed with the same
// floating-point operations, in the same order, as pocketfft's C++ T_dcst23 (scipy.fftpack.dct,
// type 2, norm None), so that imagehash's phash thresholds fall the same way even for coefficients
// that are equal in exact arithmetic and differ only by rounding.
//
// pocketfft's algorithm for even N: pre-scale c[0] and c[N-1] by 2, rotate neighbouring pairs
// (c[k+1], c[k]) -> (c[k+1] - c[k], c[k+1] + c[k]), run a backward real FFT (FFTPACK radb4 / radb2
// butterflies with factor 2 first), then combine mirrored outputs with twiddles cos(pi (k+1) / 2N).
// Only powers of two are needed here (phash sizes 32 and 64), so only radix 4 and 2 are ported.
//
// The twiddle tables, radb2 / radb4 and the DCT pre- and post-processing are ported from pocketfft
// (pocketfft_hdronly.hpp, as vendored by SciPy) and checked bit for bit against the installed
// SciPy 1.10.1 (tests/hash/python: 11,000+ random and fixture images, plus raw DCT rows).
// pocketfft's licence:
//   Copyright (C) 2010-2019 Max-Planck-Society, Copyright (C) 2019 Peter Bell.
//   Authors: Martin Reinecke, Peter Bell. All rights reserved.
//   Redistribution and use in source and binary forms, with or without modification, are
//   permitted provided that the following conditions are met:
//   * Redistributions of source code must retain the above copyright notice, this list of
//     conditions and the following disclaimer.
//   * Redistributions in binary form must reproduce the above copyright notice, this list of
//     conditions and the following disclaimer in the documentation and/or other materials
//     provided with the distribution.
//   * Neither the name of the copyright holder nor the names of its contributors may be used to
//     endorse or promote products derived from this software without specific prior written
//     permission.
//   THIS SOFTWARE IS PROVIDED BY THE COPYRIGHT HOLDERS AND CONTRIBUTORS "AS IS" AND ANY EXPRESS OR
//   IMPLIED WARRANTIES, INCLUDING, BUT NOT LIMITED TO, THE IMPLIED WARRANTIES OF MERCHANTABILITY
//   AND FITNESS FOR A PARTICULAR PURPOSE ARE DISCLAIMED. IN NO EVENT SHALL THE COPYRIGHT HOLDER OR
//   CONTRIBUTORS BE LIABLE FOR ANY DIRECT, INDIRECT, INCIDENTAL, SPECIAL, EXEMPLARY, OR
//   CONSEQUENTIAL DAMAGES (INCLUDING, BUT NOT LIMITED TO, PROCUREMENT OF SUBSTITUTE GOODS OR
//   SERVICES; LOSS OF USE, DATA, OR PROFITS; OR BUSINESS INTERRUPTION) HOWEVER CAUSED AND ON ANY
//   THEORY OF LIABILITY, WHETHER IN CONTRACT, STRICT LIABILITY, OR TORT (INCLUDING NEGLIGENCE OR
//   OTHERWISE) ARISING IN ANY WAY OUT OF THE USE OF THIS SOFTWARE, EVEN IF ADVISED OF THE
//   POSSIBILITY OF SUCH DAMAGE.
#include "hash/dct.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace cardan::hash {
namespace {

struct Cmplx {
  double r, i;
};

// pocketfft's sincos_2pibyn: exp(2 pi i k / n) for k < n, as a product of two table entries
// computed with libm cos/sin in the octant that keeps the argument small.
class Twiddles {
 public:
  explicit Twiddles(std::size_t n) : n_(n) {
    constexpr long double pi = 3.141592653589793238462643383279502884197L;
    double ang = double(0.25L * pi / n);
    std::size_t nval = (n + 2) / 2;
    shift_ = 1;
    while ((std::size_t(1) << shift_) * (std::size_t(1) << shift_) < nval) ++shift_;
    mask_ = (std::size_t(1) << shift_) - 1;
    v1_.resize(mask_ + 1);
    v1_[0] = {1.0, 0.0};
    for (std::size_t i = 1; i < v1_.size(); ++i) v1_[i] = calc(i, n, ang);
    v2_.resize((nval + mask_) / (mask_ + 1));
    v2_[0] = {1.0, 0.0};
    for (std::size_t i = 1; i < v2_.size(); ++i) v2_[i] = calc(i * (mask_ + 1), n, ang);
  }

  Cmplx operator[](std::size_t idx) const {
    if (2 * idx <= n_) {
      Cmplx x1 = v1_[idx & mask_], x2 = v2_[idx >> shift_];
      return {x1.r * x2.r - x1.i * x2.i, x1.r * x2.i + x1.i * x2.r};
    }
    idx = n_ - idx;
    Cmplx x1 = v1_[idx & mask_], x2 = v2_[idx >> shift_];
    return {x1.r * x2.r - x1.i * x2.i, -(x1.r * x2.i + x1.i * x2.r)};
  }

 private:
  static Cmplx calc(std::size_t x, std::size_t n, double ang) {
    x <<= 3;
    if (x < 4 * n) {
      if (x < 2 * n) {
        if (x < n) return {std::cos(double(x) * ang), std::sin(double(x) * ang)};
        return {std::sin(double(2 * n - x) * ang), std::cos(double(2 * n - x) * ang)};
      }
      x -= 2 * n;
      if (x < n) return {-std::sin(double(x) * ang), std::cos(double(x) * ang)};
      return {-std::cos(double(2 * n - x) * ang), std::sin(double(2 * n - x) * ang)};
    }
    x = 8 * n - x;
    if (x < 2 * n) {
      if (x < n) return {std::cos(double(x) * ang), -std::sin(double(x) * ang)};
      return {std::sin(double(2 * n - x) * ang), -std::cos(double(2 * n - x) * ang)};
    }
    x -= 2 * n;
    if (x < n) return {-std::sin(double(x) * ang), -std::cos(double(x) * ang)};
    return {-std::cos(double(2 * n - x) * ang), -std::sin(double(2 * n - x) * ang)};
  }

  std::size_t n_, mask_ = 0, shift_ = 0;
  std::vector<Cmplx> v1_, v2_;
};

inline void pm(double& a, double& b, double c, double d) {
  a = c + d;
  b = c - d;
}

// (a + ib) = conj(c + id) * (e + if)
inline void mulpm(double& a, double& b, double c, double d, double e, double f) {
  a = c * e + d * f;
  b = c * f - d * e;
}

// FFTPACK backward radix-2 butterfly (pocketfft rfftp::radb2).
void radb2(std::size_t ido, std::size_t l1, const double* cc, double* ch, const double* wa) {
  constexpr std::size_t cdim = 2;
  auto WA = [wa, ido](std::size_t x, std::size_t i) { return wa[i + x * (ido - 1)]; };
  auto CC = [cc, ido](std::size_t a, std::size_t b, std::size_t c) -> const double& {
    return cc[a + ido * (b + cdim * c)];
  };
  auto CH = [ch, ido, l1](std::size_t a, std::size_t b, std::size_t c) -> double& {
    return ch[a + ido * (b + l1 * c)];
  };
  for (std::size_t k = 0; k < l1; k++) pm(CH(0, k, 0), CH(0, k, 1), CC(0, 0, k), CC(ido - 1, 1, k));
  if ((ido & 1) == 0)
    for (std::size_t k = 0; k < l1; k++) {
      CH(ido - 1, k, 0) = 2 * CC(ido - 1, 0, k);
      CH(ido - 1, k, 1) = -2 * CC(0, 1, k);
    }
  if (ido <= 2) return;
  for (std::size_t k = 0; k < l1; ++k)
    for (std::size_t i = 2; i < ido; i += 2) {
      std::size_t ic = ido - i;
      double ti2, tr2;
      pm(CH(i - 1, k, 0), tr2, CC(i - 1, 0, k), CC(ic - 1, 1, k));
      pm(ti2, CH(i, k, 0), CC(i, 0, k), CC(ic, 1, k));
      mulpm(CH(i, k, 1), CH(i - 1, k, 1), WA(0, i - 2), WA(0, i - 1), ti2, tr2);
    }
}

// FFTPACK backward radix-4 butterfly (pocketfft rfftp::radb4).
void radb4(std::size_t ido, std::size_t l1, const double* cc, double* ch, const double* wa) {
  constexpr std::size_t cdim = 4;
  constexpr double sqrt2 = double(1.414213562373095048801688724209698L);
  auto WA = [wa, ido](std::size_t x, std::size_t i) { return wa[i + x * (ido - 1)]; };
  auto CC = [cc, ido](std::size_t a, std::size_t b, std::size_t c) -> const double& {
    return cc[a + ido * (b + cdim * c)];
  };
  auto CH = [ch, ido, l1](std::size_t a, std::size_t b, std::size_t c) -> double& {
    return ch[a + ido * (b + l1 * c)];
  };
  for (std::size_t k = 0; k < l1; k++) {
    double tr1, tr2;
    pm(tr2, tr1, CC(0, 0, k), CC(ido - 1, 3, k));
    double tr3 = 2 * CC(ido - 1, 1, k);
    double tr4 = 2 * CC(0, 2, k);
    pm(CH(0, k, 0), CH(0, k, 2), tr2, tr3);
    pm(CH(0, k, 3), CH(0, k, 1), tr1, tr4);
  }
  if ((ido & 1) == 0)
    for (std::size_t k = 0; k < l1; k++) {
      double tr1, tr2, ti1, ti2;
      pm(ti1, ti2, CC(0, 3, k), CC(0, 1, k));
      pm(tr2, tr1, CC(ido - 1, 0, k), CC(ido - 1, 2, k));
      CH(ido - 1, k, 0) = tr2 + tr2;
      CH(ido - 1, k, 1) = sqrt2 * (tr1 - ti1);
      CH(ido - 1, k, 2) = ti2 + ti2;
      CH(ido - 1, k, 3) = -sqrt2 * (tr1 + ti1);
    }
  if (ido <= 2) return;
  for (std::size_t k = 0; k < l1; ++k)
    for (std::size_t i = 2; i < ido; i += 2) {
      double ci2, ci3, ci4, cr2, cr3, cr4, ti1, ti2, ti3, ti4, tr1, tr2, tr3, tr4;
      std::size_t ic = ido - i;
      pm(tr2, tr1, CC(i - 1, 0, k), CC(ic - 1, 3, k));
      pm(ti1, ti2, CC(i, 0, k), CC(ic, 3, k));
      pm(tr4, ti3, CC(i, 2, k), CC(ic, 1, k));
      pm(tr3, ti4, CC(i - 1, 2, k), CC(ic - 1, 1, k));
      pm(CH(i - 1, k, 0), cr3, tr2, tr3);
      pm(CH(i, k, 0), ci3, ti2, ti3);
      pm(cr4, cr2, tr1, tr4);
      pm(ci2, ci4, ti1, ti4);
      mulpm(CH(i, k, 1), CH(i - 1, k, 1), WA(0, i - 2), WA(0, i - 1), ci2, cr2);
      mulpm(CH(i, k, 2), CH(i - 1, k, 2), WA(1, i - 2), WA(1, i - 1), ci3, cr3);
      mulpm(CH(i, k, 3), CH(i - 1, k, 3), WA(2, i - 2), WA(2, i - 1), ci4, cr4);
    }
}

}  // namespace

Dct2::Dct2(std::size_t n) : n_(n) {
  if (n < 4 || (n & (n - 1)) != 0) {
    throw std::invalid_argument("Dct2: length must be a power of two >= 4, got " + std::to_string(n));
  }
  // rfftp::factorize: fours, then a two moved to the front.
  std::size_t len = n;
  while (len % 4 == 0) {
    factors_.push_back(4);
    len >>= 2;
  }
  if (len % 2 == 0) {
    factors_.push_back(2);
    std::swap(factors_.front(), factors_.back());
  }
  // rfftp::comp_twiddle: the last factor needs none.
  Twiddles twid(n);
  twiddles_.resize(factors_.size());
  std::size_t l1 = 1;
  for (std::size_t k = 0; k < factors_.size(); ++k) {
    std::size_t ip = factors_[k], ido = n / (l1 * ip);
    if (k + 1 < factors_.size()) {
      auto& tw = twiddles_[k];
      tw.assign((ip - 1) * (ido - 1), 0.0);
      for (std::size_t j = 1; j < ip; ++j)
        for (std::size_t i = 1; i <= (ido - 1) / 2; ++i) {
          Cmplx t = twid[j * l1 * i];
          tw[(j - 1) * (ido - 1) + 2 * i - 2] = t.r;
          tw[(j - 1) * (ido - 1) + 2 * i - 1] = t.i;
        }
    }
    l1 *= ip;
  }
  // T_dcst23: twiddle[i] = cos(pi (i+1) / 2N), the real part of exp(2 pi i (i+1) / 4N).
  Twiddles quarter(4 * n);
  cos_.resize(n);
  for (std::size_t i = 0; i < n; ++i) cos_[i] = quarter[i + 1].r;
  work_.resize(n);
}

void Dct2::backward_rfft(double* c) const {
  double* p1 = c;
  double* p2 = work_.data();
  std::size_t l1 = 1;
  for (std::size_t k = 0; k < factors_.size(); ++k) {
    std::size_t ip = factors_[k], ido = n_ / (ip * l1);
    if (ip == 4)
      radb4(ido, l1, p1, p2, twiddles_[k].data());
    else
      radb2(ido, l1, p1, p2, twiddles_[k].data());
    std::swap(p1, p2);
    l1 *= ip;
  }
  if (p1 != c)
    for (std::size_t i = 0; i < n_; ++i) c[i] = p1[i];
}

void Dct2::operator()(double* c) const {
  const std::size_t N = n_, NS2 = (N + 1) / 2;
  c[0] *= 2;
  c[N - 1] *= 2;
  for (std::size_t k = 1; k < N - 1; k += 2) {
    double t = c[k + 1];
    c[k + 1] -= c[k];
    c[k] = t + c[k];
  }
  backward_rfft(c);
  for (std::size_t k = 1, kc = N - 1; k < NS2; ++k, --kc) {
    double t1 = cos_[k - 1] * c[kc] + cos_[kc - 1] * c[k];
    double t2 = cos_[k - 1] * c[k] - cos_[kc - 1] * c[kc];
    c[k] = 0.5 * (t1 + t2);
    c[kc] = 0.5 * (t1 - t2);
  }
  c[NS2] *= cos_[NS2 - 1];
}

void dct2_axis0_then_axis1(std::vector<double>& a, std::size_t rows, std::size_t cols) {
  if (a.size() != rows * cols) throw std::invalid_argument("dct2: array size mismatch");
  // scipy.fftpack.dct(scipy.fftpack.dct(a, axis=0), axis=1): down each column first.
  {
    Dct2 plan(rows);
    std::vector<double> line(rows);
    for (std::size_t j = 0; j < cols; ++j) {
      for (std::size_t i = 0; i < rows; ++i) line[i] = a[i * cols + j];
      plan(line.data());
      for (std::size_t i = 0; i < rows; ++i) a[i * cols + j] = line[i];
    }
  }
  Dct2 plan(cols);
  for (std::size_t i = 0; i < rows; ++i) plan(a.data() + i * cols);
}

}  // namespace cardan::hash
