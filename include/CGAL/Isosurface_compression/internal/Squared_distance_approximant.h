// SPDX-License-Identifier: LGPL-3.0-or-later
// A lazily evaluated local quadratic approximant of the squared distance to a triangle
// surface (the d2Tree idea of Mitra, Gelfand, Pottmann, Guibas 2004, on a uniform lattice).
//
// The squared distance d^2(y) to the surface is sampled on the lattice of spacing h = 1/2
// voxel (twice the grid resolution). Around each sample point k h, in the box of half-width
// h/2, d^2 is approximated by the quadratic
//   q_k(u) = c0 + c1 u + c2 v + c3 w + c4 u^2 + c5 v^2 + c6 w^2 + c7 uv + c8 vw + c9 uw,
// u = (y - k h) / h, fitted by least squares to the 27 samples {k-1, k, k+1}^3. The design
// matrix of that fit is the same for every lattice point (only translations are fitted), so
// its pseudo-inverse (10 x 27) is computed once; a fit is then one 10 x 27 product.
// Samples and fits are computed on first use and cached, so only the neighbourhood the
// registration visits is ever evaluated. Exact squared distances come from CGAL's AABB tree.
// Units: lattice units (voxels) in and out; gradient and Hessian with respect to y.
#ifndef CGAL_ISOSURFACE_COMPRESSION_INTERNAL_SQUARED_DISTANCE_APPROXIMANT_H
#define CGAL_ISOSURFACE_COMPRESSION_INTERNAL_SQUARED_DISTANCE_APPROXIMANT_H

#include <CGAL/Isosurface_compression/internal/Contouring.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {
namespace internal {

/// A local quadratic model of d^2 at a point: value, gradient and Hessian.
struct Quadratic_model {
  double value = 0;
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
};

class Squared_distance_approximant {
  using Kernel = CGAL::Simple_cartesian<double>;
  using Triangles = std::vector<Kernel::Triangle_3>;
  using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

public:
  static constexpr double spacing = 0.5;

  /// Copies the triangles of `surface` (lattice units); degenerate ones are skipped.
  explicit Squared_distance_approximant(const Triangle_soup& surface) {
    triangles_.reserve(surface.triangles.size());
    auto point = [&](std::uint32_t i) {
      const auto& p = surface.points[i];
      return Kernel::Point_3(p[0], p[1], p[2]);
    };
    for (const auto& t : surface.triangles) {
      const Kernel::Triangle_3 tri(point(t[0]), point(t[1]), point(t[2]));
      if (!tri.is_degenerate()) triangles_.push_back(tri);
    }
    tree_.insert(triangles_.cbegin(), triangles_.cend());
    tree_.accelerate_distance_queries();
  }

  bool empty() const { return triangles_.empty(); }

  /// Exact squared distance to the surface.
  double squared_distance(const Eigen::Vector3d& y) const {
    return tree_.squared_distance(Kernel::Point_3(y[0], y[1], y[2]));
  }

  /// The cached sample at the lattice point nearest y (for coarse searches).
  double nearest_sample(const Eigen::Vector3d& y) {
    return sample({{std::llround(y[0] / spacing), std::llround(y[1] / spacing), std::llround(y[2] / spacing)}});
  }

  /// The squared distance at the point nearest y of the coarser lattice of spacing
  /// 2^(level - 1) voxels (level >= 1; level 0 is nearest_sample()), cached per level: the
  /// downsampled distance of the hierarchical motion search.
  double coarse_sample(const Eigen::Vector3d& y, int level) {
    if (level == 0) return nearest_sample(y);
    const double h = std::ldexp(1.0, level - 1);
    const std::array<std::int64_t, 3> k{{std::llround(y[0] / h), std::llround(y[1] / h), std::llround(y[2] / h)}};
    if (coarse_.size() < std::size_t(level)) coarse_.resize(std::size_t(level));
    auto [it, inserted] = coarse_[std::size_t(level - 1)].try_emplace(key(k), 0.0);
    if (inserted) it->second = squared_distance(h * Eigen::Vector3d(double(k[0]), double(k[1]), double(k[2])));
    return it->second;
  }

  /// The approximant q_k valid around y (k = the nearest sample point of spacing h).
  Quadratic_model model(const Eigen::Vector3d& y) {
    std::array<std::int64_t, 3> k;
    for (int a = 0; a < 3; ++a) k[a] = std::llround(y[a] / spacing);
    const Coefficients& c = coefficients(k);
    const Eigen::Vector3d u = (y - spacing * Eigen::Vector3d(double(k[0]), double(k[1]), double(k[2]))) / spacing;
    Quadratic_model m;
    m.value = c[0] + c[1] * u[0] + c[2] * u[1] + c[3] * u[2] + c[4] * u[0] * u[0] +
              c[5] * u[1] * u[1] + c[6] * u[2] * u[2] + c[7] * u[0] * u[1] + c[8] * u[1] * u[2] +
              c[9] * u[0] * u[2];
    const double s = 1 / spacing;  // d/dy = (1/h) d/du
    m.gradient = s * Eigen::Vector3d(c[1] + 2 * c[4] * u[0] + c[7] * u[1] + c[9] * u[2],
                                     c[2] + 2 * c[5] * u[1] + c[7] * u[0] + c[8] * u[2],
                                     c[3] + 2 * c[6] * u[2] + c[8] * u[1] + c[9] * u[0]);
    m.hessian << 2 * c[4], c[7], c[9], c[7], 2 * c[5], c[8], c[9], c[8], 2 * c[6];
    m.hessian *= s * s;
    return m;
  }

  /// Number of exact distance samples evaluated so far (the cost of the laziness).
  std::size_t evaluated_samples() const { return samples_.size(); }

private:
  using Coefficients = Eigen::Matrix<double, 10, 1>;

  static std::uint64_t key(const std::array<std::int64_t, 3>& k) {
    // Sample indices lie in [-2^19, 2^19) for every supported grid and any sane motion.
    const std::uint64_t m = (std::uint64_t(1) << 21) - 1;
    return (std::uint64_t(k[2] + (1 << 20)) & m) << 42 | (std::uint64_t(k[1] + (1 << 20)) & m) << 21 |
           (std::uint64_t(k[0] + (1 << 20)) & m);
  }

  // The shared least-squares fit: rows = the 27 offsets in {-1,0,1}^3 (x fastest).
  static const Eigen::Matrix<double, 10, 27>& pseudo_inverse() {
    static const Eigen::Matrix<double, 10, 27> p = [] {
      Eigen::Matrix<double, 27, 10> a;
      for (int i = 0; i < 27; ++i) {
        const double u = i % 3 - 1, v = (i / 3) % 3 - 1, w = i / 9 - 1;
        a.row(i) << 1, u, v, w, u * u, v * v, w * w, u * v, v * w, u * w;
      }
      return Eigen::Matrix<double, 10, 27>((a.transpose() * a).inverse() * a.transpose());
    }();
    return p;
  }

  double sample(const std::array<std::int64_t, 3>& k) {
    auto [it, inserted] = samples_.try_emplace(key(k), 0.0);
    if (inserted)
      it->second = squared_distance(spacing * Eigen::Vector3d(double(k[0]), double(k[1]), double(k[2])));
    return it->second;
  }

  const Coefficients& coefficients(const std::array<std::int64_t, 3>& k) {
    auto [it, inserted] = fits_.try_emplace(key(k));
    if (inserted) {
      Eigen::Matrix<double, 27, 1> values;
      for (int i = 0; i < 27; ++i)
        values[i] = sample({{k[0] + i % 3 - 1, k[1] + (i / 3) % 3 - 1, k[2] + i / 9 - 1}});
      it->second = pseudo_inverse() * values;
    }
    return it->second;
  }

  Triangles triangles_;
  Tree tree_;
  std::unordered_map<std::uint64_t, double> samples_;
  std::unordered_map<std::uint64_t, Coefficients> fits_;
  std::vector<std::unordered_map<std::uint64_t, double>> coarse_;  // per level >= 1
};

}  // namespace internal
}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
