// SPDX-License-Identifier: LGPL-3.0-or-later
// K fields sampled at the nodes of a regular grid (origin o, spacing h, n_x * n_y * n_z nodes)
// and their trilinear interpolation: with p = o + h (c + t), c the cell, t in [0, 1]^3,
//   v(p) = sum over the 8 corners k in {0, 1}^3 of prod_a (k_a t_a + (1 - k_a)(1 - t_a)) v(c + k).
// Exact on fields linear along each axis; for a smooth field the error is at most
// (h^2 / 8) sum_a max |d^2 v / dx_a^2| over the cell. Written by hand: the trilinear
// interpolation CGAL 5.5 has (Mesh_3's Sizing_grid, the Image_3 wrappers) serves one scalar of
// its own package's data, not K fields at arbitrary points.
#ifndef CGAL_SURFACE_MESH_MATCHING_INTERNAL_TRILINEAR_GRID_H
#define CGAL_SURFACE_MESH_MATCHING_INTERNAL_TRILINEAR_GRID_H

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace CGAL {
namespace Surface_mesh_matching {
namespace internal {

template <int K>
class Trilinear_grid {
public:
  using Values = Eigen::Matrix<double, 1, K>;
  using Node_values = Eigen::Matrix<double, Eigen::Dynamic, K, Eigen::RowMajor>;

  Trilinear_grid() = default;
  /// The grid of spacing `h` whose nodes cover the box [low, high] (its far corner rounded up;
  /// at least one cell along each axis).
  Trilinear_grid(const Eigen::RowVector3d& low, const Eigen::RowVector3d& high, double h) : origin_(low), h_(h) {
    for (int a = 0; a < 3; ++a) size_[a] = std::max<std::size_t>(2, std::size_t(std::ceil((high(a) - low(a)) / h)) + 1);
  }

  std::size_t number_of_nodes() const { return size_[0] * size_[1] * size_[2]; }
  double spacing() const { return h_; }
  /// The position of node `n` (x fastest, then y, then z), the row order of `set_values()`.
  Eigen::RowVector3d node(std::size_t n) const {
    const std::size_t x = n % size_[0], y = (n / size_[0]) % size_[1], z = n / (size_[0] * size_[1]);
    return origin_ + h_ * Eigen::RowVector3d(double(x), double(y), double(z));
  }
  void set_values(Node_values values) { values_ = std::move(values); }

  /// Whether `p` lies in the grid's box (where `interpolate()` may be called).
  bool contains(const Eigen::RowVector3d& p) const {
    for (int a = 0; a < 3; ++a) {
      const double u = (p(a) - origin_(a)) / h_;
      if (!(u >= 0 && u <= double(size_[a] - 1))) return false;
    }
    return true;
  }
  Values interpolate(const Eigen::RowVector3d& p) const {
    std::array<std::size_t, 3> c;
    std::array<double, 3> t;
    for (int a = 0; a < 3; ++a) {
      const double u = (p(a) - origin_(a)) / h_;
      c[a] = std::min(std::size_t(u), size_[a] - 2);  // the far face belongs to the last cell
      t[a] = u - double(c[a]);
    }
    Values v = Values::Zero();
    for (int k = 0; k < 8; ++k) {
      const int kx = k & 1, ky = (k >> 1) & 1, kz = k >> 2;
      const double w = (kx ? t[0] : 1 - t[0]) * (ky ? t[1] : 1 - t[1]) * (kz ? t[2] : 1 - t[2]);
      v += w * values_.row(Eigen::Index((c[0] + kx) + size_[0] * ((c[1] + ky) + size_[1] * (c[2] + kz))));
    }
    return v;
  }

private:
  Eigen::RowVector3d origin_ = Eigen::RowVector3d::Zero();
  double h_ = 1;
  std::array<std::size_t, 3> size_{{2, 2, 2}};
  Node_values values_;
};

}  // namespace internal
}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
