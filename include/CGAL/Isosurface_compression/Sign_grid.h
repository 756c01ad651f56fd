// SPDX-License-Identifier: LGPL-3.0-or-later
// Scalar volumes and their sign grids.
//
// A Scalar_grid holds nx*ny*nz samples (x fastest) with a voxel spacing. Its sign grid is the
// binary inside/outside image on a (2^n+1)^3 lattice, n minimal with 2^n + 1 >= max(dims) + 2:
// sample (i,j,k) sits at lattice point (i+1, j+1, k+1), and every other lattice point is
// outside, so the isosurface is always closed. With the signed field
//   f = isovalue - v   (Inside::above: inside where v > isovalue, e.g. densities, MRI),
//   f = v - isovalue   (Inside::below: inside where v < isovalue, e.g. signed distances),
// a lattice point is inside iff f < 0. Bits are stored row by row (x fastest), each row padded
// to whole 64-bit words, so that row operations are word operations.
#ifndef CGAL_ISOSURFACE_COMPRESSION_SIGN_GRID_H
#define CGAL_ISOSURFACE_COMPRESSION_SIGN_GRID_H

#include <CGAL/Isosurface_compression/Errors.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {

/// Largest lattice exponent the codec accepts: 513^3 points (a 17 MB sign grid).
constexpr int max_grid_exponent = 9;

/// A dense scalar volume: values[i + nx*(j + ny*k)], spacing in world units per voxel.
struct Scalar_grid {
  std::array<std::size_t, 3> dims{{0, 0, 0}};
  std::vector<float> values;
  std::array<double, 3> spacing{{1.0, 1.0, 1.0}};

  float at(std::size_t i, std::size_t j, std::size_t k) const {
    return values[i + dims[0] * (j + dims[1] * k)];
  }
};

/// Which side of the isovalue is the inside of the surface.
enum class Inside : std::uint8_t { above = 0, below = 1 };

/// A (2^n+1)^3 bit lattice (the sign grid: true = inside; also used as a "known" mask).
class Sign_grid {
public:
  Sign_grid() = default;
  explicit Sign_grid(int exponent)
      : exponent_(exponent), size_((std::uint32_t(1) << exponent) + 1),
        words_per_row_((size_ + 63) / 64),
        words_(std::size_t(words_per_row_) * size_ * size_, 0) {}

  int exponent() const { return exponent_; }
  /// Points per axis, 2^n + 1.
  std::uint32_t size() const { return size_; }

  bool get(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
    return (words_[row(y, z) + (x >> 6)] >> (x & 63)) & 1u;
  }
  void set(std::uint32_t x, std::uint32_t y, std::uint32_t z, bool v) {
    std::uint64_t& w = words_[row(y, z) + (x >> 6)];
    const std::uint64_t m = std::uint64_t(1) << (x & 63);
    w = v ? (w | m) : (w & ~m);
  }
  /// Sets every point of the closed box [lo, hi] to v.
  void fill_box(std::array<std::uint32_t, 3> lo, std::array<std::uint32_t, 3> hi, bool v) {
    for (std::uint32_t z = lo[2]; z <= hi[2]; ++z)
      for (std::uint32_t y = lo[1]; y <= hi[1]; ++y) fill_row(y, z, lo[0], hi[0], v);
  }
  /// The words of row (y, z); bit x of the row is bit x&63 of word x>>6.
  const std::uint64_t* row_words(std::uint32_t y, std::uint32_t z) const {
    return words_.data() + row(y, z);
  }
  std::uint32_t words_per_row() const { return words_per_row_; }
  std::size_t count() const {
    std::size_t c = 0;
    for (std::uint64_t w : words_) c += static_cast<std::size_t>(__builtin_popcountll(w));
    return c;
  }
  bool operator==(const Sign_grid& o) const {
    return exponent_ == o.exponent_ && words_ == o.words_;
  }
  bool operator!=(const Sign_grid& o) const { return !(*this == o); }

private:
  std::size_t row(std::uint32_t y, std::uint32_t z) const {
    return (std::size_t(z) * size_ + y) * words_per_row_;
  }
  // Bits x0 .. x1 of row (y, z): masked first and last words, whole words in between.
  void fill_row(std::uint32_t y, std::uint32_t z, std::uint32_t x0, std::uint32_t x1, bool v) {
    std::uint64_t* w = words_.data() + row(y, z);
    const std::uint32_t b0 = x0 >> 6, b1 = x1 >> 6;
    const std::uint64_t all = ~std::uint64_t(0);
    const std::uint64_t first = all << (x0 & 63), last = all >> (63 - (x1 & 63));
    auto apply = [&](std::uint64_t& word, std::uint64_t m) { word = v ? (word | m) : (word & ~m); };
    if (b0 == b1) {
      apply(w[b0], first & last);
      return;
    }
    apply(w[b0], first);
    for (std::uint32_t b = b0 + 1; b < b1; ++b) w[b] = v ? all : 0;
    apply(w[b1], last);
  }
  int exponent_ = 0;
  std::uint32_t size_ = 0, words_per_row_ = 0;
  std::vector<std::uint64_t> words_;
};

/// Smallest lattice exponent n with 2^n + 1 >= max(dims) + 2.
inline int grid_exponent_for(const std::array<std::size_t, 3>& dims) {
  const std::size_t m = std::max({dims[0], dims[1], dims[2]}) + 2;
  int n = 1;
  while ((std::size_t(1) << n) + 1 < m) ++n;
  return n;
}

/// The signed field f of a volume on the padded lattice (f < 0 inside), for extraction.
class Signed_field {
public:
  Signed_field(const Scalar_grid& volume, double isovalue, Inside inside)
      : volume_(volume), isovalue_(isovalue), inside_(inside) {
    const auto& d = volume.dims;
    if (d[0] == 0 || d[1] == 0 || d[2] == 0)
      throw Invalid_input("volume has a zero dimension");
    if (volume.values.size() != d[0] * d[1] * d[2])
      throw Invalid_input("volume holds " + std::to_string(volume.values.size()) +
                          " values, its dimensions need " + std::to_string(d[0] * d[1] * d[2]));
    exponent_ = grid_exponent_for(d);
    if (exponent_ > max_grid_exponent)
      throw Invalid_input("volume too large: the codec handles at most " +
                          std::to_string((1 << max_grid_exponent) - 1) + " samples per axis");
    if (!std::isfinite(isovalue)) throw Invalid_input("isovalue is not finite");
    float lo = volume.values[0], hi = volume.values[0];
    for (float v : volume.values) {
      if (!std::isfinite(v)) throw Invalid_input("volume contains a NaN or infinite value");
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    min_ = lo;
    max_ = hi;
    pad_ = std::max({1.0, std::abs(double(hi) - isovalue), std::abs(double(lo) - isovalue)});
  }

  int exponent() const { return exponent_; }
  float min_value() const { return min_; }
  float max_value() const { return max_; }

  /// f at lattice point (x, y, z); positive (outside) off the data.
  double operator()(std::int64_t x, std::int64_t y, std::int64_t z) const {
    const auto& d = volume_.dims;
    if (x < 1 || y < 1 || z < 1 || x > std::int64_t(d[0]) || y > std::int64_t(d[1]) ||
        z > std::int64_t(d[2]))
      return pad_;
    const double v = volume_.at(std::size_t(x - 1), std::size_t(y - 1), std::size_t(z - 1));
    return inside_ == Inside::above ? isovalue_ - v : v - isovalue_;
  }

  /// The sign grid: bit set where f < 0.
  Sign_grid sign_grid() const {
    Sign_grid g(exponent_);
    const auto& d = volume_.dims;
    for (std::size_t k = 0; k < d[2]; ++k)
      for (std::size_t j = 0; j < d[1]; ++j)
        for (std::size_t i = 0; i < d[0]; ++i)
          if ((*this)(std::int64_t(i + 1), std::int64_t(j + 1), std::int64_t(k + 1)) < 0)
            g.set(std::uint32_t(i + 1), std::uint32_t(j + 1), std::uint32_t(k + 1), true);
    return g;
  }

private:
  const Scalar_grid& volume_;
  double isovalue_;
  Inside inside_;
  int exponent_ = 1;
  float min_ = 0, max_ = 0;
  double pad_ = 1;
};

}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
