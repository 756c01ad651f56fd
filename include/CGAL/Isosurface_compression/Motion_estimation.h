// SPDX-License-Identifier: LGPL-3.0-or-later
// Macroblock motion estimation by local surface registration (the text's section 2.4.2).
//
// The grid cells are grouped into macroblocks of B^3 cells (B = block_size). For each block
// holding vertices P_j of the new surface, a translation T_j registers them to the previous
// decoded surface S:
//   T_j = argmin_T  sum_{p in P_j} d2(p + T),
// d2 the squared distance to S (Squared_distance_approximant.h), robustly truncated at
// 1 voxel^2 so that parts of the block that have no counterpart in S (topology changes) do
// not drag the fit. Three stages:
// 1. Coarse integer search (fast motion): candidates 0 and the vectors of the already
//    estimated neighbouring blocks (-x, -y, -z), rounded to whole voxels, then descent over the
//    26 integer neighbours while the truncated cost falls, within search_radius (the
//    predictive search of Chalidabhongse and Kuo 1997, in 3-D); cost evaluated on up to
//    search_samples vertices of the block with the cached distance samples (each vertex
//    rounded to the half-voxel lattice, the same rounding for every integer offset), which
//    the fits then reuse.
// 2. Gauss-Newton from there: with the local quadratics q_p of d2 at p + T, the step t solves
//   (sum_p H_p + mu I) t = -sum_p grad q_p,
//    damped Levenberg-Marquardt style (mu grows until the model cost falls), at most 1 voxel
//    per step; stops when |t| < 1e-5 voxel or after max_iterations.
// 3. Quality check: the RMS exact distance of the block's vertices (truncated at 1 voxel) at
//    the final T; above max_registration_error the block is a no-motion block (coded
//    statically).
// Sign convention: p + T lies on the previous surface, so a shape that moved by m gives
// T = -m. Complexity: per block, O(iterations * |P_j|) approximant look-ups, each lazily
// fitting at most once.
#ifndef CGAL_ISOSURFACE_COMPRESSION_MOTION_ESTIMATION_H
#define CGAL_ISOSURFACE_COMPRESSION_MOTION_ESTIMATION_H

#include <CGAL/Isosurface_compression/Squared_distance_approximant.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <tuple>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {

struct Motion_options {
  /// Macroblock edge in voxels.
  unsigned block_size = 8;
  /// Range of the integer search, in voxels per axis.
  int search_radius = 4;
  /// Vertices of a block used by the integer search.
  std::size_t search_samples = 32;
  /// Gauss-Newton iterations at most.
  int max_iterations = 20;
  /// RMS registration error (voxels) above which a block gets no motion vector.
  double max_registration_error = 0.25;
};

/// The estimated motion of one macroblock.
struct Block_motion {
  bool has_motion = false;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double rms_error = 0;  // truncated RMS distance at `translation`, voxels
};

namespace internal {

constexpr double registration_truncation = 1.0;  // voxel^2

/// The block of a cell, packed like a cell key (so keys sort blocks in raster order).
inline Cell_key block_of(const std::array<std::uint32_t, 3>& cell_origin, unsigned block_size) {
  return cell_key(cell_origin[0] / block_size, cell_origin[1] / block_size, cell_origin[2] / block_size);
}

inline Eigen::Vector3d to_eigen(const Vec3& p) { return Eigen::Vector3d(p[0], p[1], p[2]); }

class Block_registration {
public:
  Block_registration(Squared_distance_approximant& d2, const std::vector<Vec3>& points,
                     const std::vector<std::uint32_t>& members, const Motion_options& o)
      : d2_(d2), options_(o) {
    for (std::uint32_t i : members) points_.push_back(to_eigen(points[i]));
  }

  /// Truncated mean squared distance of `count` evenly spaced vertices at T, exact or from
  /// the nearest lattice samples.
  template <bool exact>
  double cost(const Eigen::Vector3d& T, std::size_t count) const {
    count = std::min(count, points_.size());
    const std::size_t stride = points_.size() / count;
    double sum = 0;
    for (std::size_t i = 0; i < count; ++i) {
      const Eigen::Vector3d y = points_[i * stride] + T;
      sum += std::min(registration_truncation, exact ? d2_.squared_distance(y) : d2_.nearest_sample(y));
    }
    return sum / double(count);
  }

  Eigen::Vector3d integer_search(const std::vector<Eigen::Vector3d>& candidates) const {
    const std::size_t n = options_.search_samples;
    Eigen::Vector3d best = Eigen::Vector3d::Zero();
    double best_cost = cost<false>(best, n);
    const double r = options_.search_radius;
    auto inside = [&](const Eigen::Vector3d& T) { return T.cwiseAbs().maxCoeff() <= r; };
    for (const Eigen::Vector3d& candidate : candidates) {
      const Eigen::Vector3d T = candidate.array().round();
      if (!inside(T)) continue;
      const double c = cost<false>(T, n);
      if (c < best_cost) std::tie(best, best_cost) = std::make_pair(T, c);
    }
    for (bool moved = true; moved;) {
      moved = false;
      const Eigen::Vector3d centre = best;
      for (int i = 0; i < 27; ++i) {
        const Eigen::Vector3d T = centre + Eigen::Vector3d(i % 3 - 1, (i / 3) % 3 - 1, i / 9 - 1);
        if (i == 13 || !inside(T)) continue;
        const double c = cost<false>(T, n);
        if (c < best_cost) {
          std::tie(best, best_cost) = std::make_pair(T, c);
          moved = true;
        }
      }
    }
    return best;
  }

  /// Sums the truncated local models at T; returns the model cost.
  double linearize(const Eigen::Vector3d& T, Eigen::Matrix3d* H, Eigen::Vector3d* g) {
    double cost = 0;
    if (H) H->setZero();
    if (g) g->setZero();
    for (const Eigen::Vector3d& p : points_) {
      const Quadratic_model m = d2_.model(p + T);
      if (m.value > registration_truncation) {
        cost += registration_truncation;
        continue;
      }
      cost += std::max(0.0, m.value);
      if (H) *H += m.hessian;
      if (g) *g += m.gradient;
    }
    return cost;
  }

  Eigen::Vector3d gauss_newton(Eigen::Vector3d T) {
    Eigen::Matrix3d H;
    Eigen::Vector3d g;
    double cost = linearize(T, &H, &g);
    double mu = 1e-3 * std::max(H.trace() / 3, 1e-9);
    for (int it = 0; it < options_.max_iterations; ++it) {
      bool accepted = false;
      for (int tries = 0; tries < 8 && !accepted; ++tries) {
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(H);
        const double shift = std::max(0.0, -eig.eigenvalues().minCoeff()) + mu;
        Eigen::Vector3d t = (H + shift * Eigen::Matrix3d::Identity()).ldlt().solve(-g);
        if (!t.allFinite()) break;
        if (t.norm() > 1) t.normalize();
        const double trial = linearize(T + t, nullptr, nullptr);
        if (trial < cost) {
          T += t;
          mu = std::max(mu / 3, 1e-12);
          accepted = true;
          if (t.norm() < 1e-5) return T;
          cost = linearize(T, &H, &g);
        } else {
          mu = 10 * std::max(mu, 1e-6 * std::max(H.trace(), 1.0));
        }
      }
      if (!accepted) break;
    }
    return T;
  }

  double rms_error(const Eigen::Vector3d& T) const { return std::sqrt(cost<true>(T, points_.size())); }

private:
  Squared_distance_approximant& d2_;
  const Motion_options& options_;
  std::vector<Eigen::Vector3d> points_;
};

}  // namespace internal

/// Estimates the motion of every block holding points. `points` are the new frame's
/// vertices (lattice units), `blocks[i]` the block key of point i; `previous` approximates the
/// squared distance to the previous decoded surface. Returns the motions by block key.
inline std::map<Cell_key, Block_motion> estimate_block_motion(
    const std::vector<internal::Vec3>& points, const std::vector<Cell_key>& blocks,
    Squared_distance_approximant& previous, const Motion_options& options) {
  std::map<Cell_key, std::vector<std::uint32_t>> members;
  for (std::uint32_t i = 0; i < points.size(); ++i) members[blocks[i]].push_back(i);
  std::map<Cell_key, Block_motion> out;
  if (previous.empty()) {
    for (const auto& m : members) out[m.first] = Block_motion{};
    return out;
  }
  for (const auto& [key, list] : members) {  // raster order: the -x, -y, -z blocks come first
    internal::Block_registration r(previous, points, list, options);
    std::vector<Eigen::Vector3d> candidates;
    const auto b = cell_origin(key);
    for (int a = 0; a < 3; ++a) {
      if (b[a] == 0) continue;
      auto n = b;
      --n[a];
      const auto it = out.find(cell_key(n[0], n[1], n[2]));
      if (it != out.end() && it->second.has_motion) candidates.push_back(it->second.translation);
    }
    Block_motion m;
    m.translation = r.gauss_newton(r.integer_search(candidates));
    m.rms_error = r.rms_error(m.translation);
    m.has_motion = m.rms_error <= options.max_registration_error;
    out[key] = m;
  }
  return out;
}

}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
