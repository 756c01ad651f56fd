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
// 1. Integer search (fast motion): candidates 0, the vectors of the already estimated
//    neighbouring blocks (-x, -y, -z) and those of the block and its six neighbours in the
//    previous frame's field, rounded to whole voxels; descent over the 26 integer neighbours
//    from the best while the truncated cost falls, within search_radius (the predictive
//    search of Chalidabhongse and Kuo 1997, in 3-D). Where that leaves the block unregistered
//    (mean cost above max_registration_error^2), a coarse-to-fine search (hierarchical_search):
//    at level L = L0 .. 0 (2^L0 <= search_radius / 2) a descent in steps of h = 2^L over the
//    squared distance sampled on the lattice of spacing h / 2 and truncated at h^2 (so a
//    shape 16 voxels away still pulls the coarse levels), each level starting where the
//    coarser one stopped; the better of the two searches is kept. Costs are evaluated on up to
//    search_samples vertices of the block with the cached distance samples (each vertex
//    rounded to the level's lattice, the same rounding for every integer offset), which the
//    fits then reuse.
// 2. Gauss-Newton from there: with the local quadratics q_p of d2 at p + T, the step t solves
//   (sum_p H_p + mu I) t = -sum_p grad q_p,
//    damped Levenberg-Marquardt style (mu grows until the model cost falls), at most 1 voxel
//    per step; stops when |t| < 1e-5 voxel or after max_iterations.
// 3. Choice per block: the RMS exact distance e of the block's vertices (truncated at 1 voxel)
//    at the final T; above max_registration_error the block is a no-motion block (coded
//    statically); below, it is one too if the rate model says static coding is cheaper:
//      bits(predicted) = motion + sum_p min(7, 1 + 3 log2(1 + e_p / normal_step)),
//      motion = 1 + sum_a (1 + 2 log2(1 + |T_a - P_a| / motion_step)),
//      bits(static) = 1 + 7 |P_j|,
//    P the vector the motion coder will predict the node's from: the median (three), the mean
//    (two) or the value (one) of the -x, -y, -z neighbours' vectors at the node's origin,
//    those of earlier macroblocks as chosen and those inside the macroblock as chosen for the
//    subtrees solved so far (0 with none: internal/Motion_coder.h); 7 bits is about what a static vertex costs at the default steps,
//    and the log terms what an adaptive code of a Laplacian residual of that scale costs (the
//    residual's weight 3 measured best of 1.5, 2, 3, 4, 6 on the deforming metaballs at 8
//    voxels per frame, and better than 2 on the slow ones and the advected level set; the
//    motion's weight 1 best of 0.5, 1, 2).
// (Earlier, P was the parent node's vector where there was one, which the coder never
// predicts from: split and mode decisions then saw cheap vectors that cost 10-20 bits per
// component in the stream. The coder's own predictor makes the deforming metaballs at 8
// voxels per frame 1.4 % smaller, their motion section 7 %.)
// Variable block sizes: each macroblock (block_size^3) is an octree down to min_block_size^3;
// a node's motion is estimated as above (its parent's vector one more candidate), and a node
// is split where the children's bits plus one split flag are below its own (bottom-up, i.e.
// the rate-optimal pruning of the tree under the rate model). Distortion does not enter: it is
// fixed by the quantization steps, so minimizing the rate is the rate-distortion choice.
// B-frames: each node is registered to both references (the previous and the next reference
// frame) and takes the cheapest of four modes under the same rate model: static, forward or
// backward (one vector, bits as above) or bidirectional (both vectors; the prediction is the
// mean of the two, whose error, for independent errors e_p and e'_p, is sqrt(e_p^2 + e'_p^2) / 2
// in the residual term); each mode codes one motion bit per reference. The previous P-frame's
// field, scaled by the B-frame's share of the distance between the references (negated
// towards the next one), adds search candidates.
// Affine leaves (affine_motion): a leaf of 8^3 or more with at least 12 vertices is also
// registered by an affine map y = p + t + M (p - c) to each reference it registered to by a
// translation (c the leaf's centre; Gauss-Newton over the 12 parameters from the translation,
// J = dy/d(t, M), the same damping); its bits are the translation's with the vector t, plus
// M's 9 entries priced as components in units of motion_step / B (B the leaf's edge: the
// displacement M adds at the leaf's faces, in half motion steps), plus a flag bit that every
// leaf of 8^3 or more with a vector towards that reference pays; where its RMS distance passes
// max_registration_error it is one more alternative for that reference, and the modes above
// take, per reference they use, the translation or the affine map, whichever gives the
// fewest bits (a B-frame's bidirectional mode may thus mix the two). (A scale
// per block, M = s I or diagonal, registered worse and made P-frames larger than I-frames on
// the deforming metaballs; affine leaves at 16^3 only gained half of what 8^3 and 16^3 gain
// on the Enright frames.)
// Sign convention: p + T lies on the previous surface, so a shape that moved by m gives
// T = -m. Complexity: per block, O(iterations * |P_j|) approximant look-ups, each lazily
// fitting at most once.
#ifndef CGAL_ISOSURFACE_COMPRESSION_INTERNAL_MOTION_ESTIMATION_H
#define CGAL_ISOSURFACE_COMPRESSION_INTERNAL_MOTION_ESTIMATION_H

#include <CGAL/Isosurface_compression/Encoder_options.h>
#include <CGAL/Isosurface_compression/internal/Squared_distance_approximant.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <tuple>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {
namespace internal {

/// The estimated motion of one block.
struct Block_motion {
  bool has_motion = false;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  /// An affine leaf's matrix M: x moves by translation + M (x - c), c the leaf's centre.
  std::optional<Eigen::Matrix3d> gradient;
  double rms_error = 0;  // truncated RMS distance at `translation`, voxels
  unsigned size = 0;     // edge of the (octree leaf) block the motion belongs to, voxels
};

/// The quantization steps the rate model of the block decisions assumes, voxels.
struct Motion_rate {
  double normal_step = 1.0 / 32;
  double motion_step = 1.0 / 64;
};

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

  /// Truncated mean squared distance of `count` evenly spaced vertices at T: exact (level < 0)
  /// or from the samples of `level` (Squared_distance_approximant::coarse_sample), truncated
  /// at 4^level voxel^2.
  double cost(const Eigen::Vector3d& T, std::size_t count, int level) const {
    count = std::min(count, points_.size());
    const std::size_t stride = points_.size() / count;
    const double truncation = registration_truncation * std::ldexp(1.0, 2 * std::max(level, 0));
    double sum = 0;
    for (std::size_t i = 0; i < count; ++i) {
      const Eigen::Vector3d y = points_[i * stride] + T;
      sum += std::min(truncation, level < 0 ? d2_.squared_distance(y) : d2_.coarse_sample(y, level));
    }
    return sum / double(count);
  }

  /// Descent in steps of 2^level over the 26 neighbours while the level's cost falls.
  Eigen::Vector3d descend(Eigen::Vector3d best, int level) const {
    const std::size_t n = options_.search_samples;
    const double h = std::ldexp(1.0, level), r = options_.search_radius;
    double best_cost = cost(best, n, level);
    for (bool moved = true; moved;) {
      moved = false;
      const Eigen::Vector3d centre = best;
      for (int i = 0; i < 27; ++i) {
        const Eigen::Vector3d T = centre + h * Eigen::Vector3d(i % 3 - 1, (i / 3) % 3 - 1, i / 9 - 1);
        if (i == 13 || T.cwiseAbs().maxCoeff() > r) continue;
        const double c = cost(T, n, level);
        if (c < best_cost) {
          std::tie(best, best_cost) = std::make_pair(T, c);
          moved = true;
        }
      }
    }
    return best;
  }

  Eigen::Vector3d integer_search(const std::vector<Eigen::Vector3d>& candidates) const {
    const std::size_t n = options_.search_samples;
    Eigen::Vector3d best = Eigen::Vector3d::Zero();
    double best_cost = cost(best, n, 0);
    for (const Eigen::Vector3d& candidate : candidates) {
      const Eigen::Vector3d T = candidate.array().round();
      if (T.cwiseAbs().maxCoeff() > options_.search_radius) continue;
      const double c = cost(T, n, 0);
      if (c < best_cost) std::tie(best, best_cost) = std::make_pair(T, c);
    }
    const Eigen::Vector3d predictive = descend(best, 0);
    const double predictive_cost = cost(predictive, n, 0);
    const double registered = options_.max_registration_error * options_.max_registration_error;
    if (!options_.hierarchical_search || predictive_cost <= registered) return predictive;
    int top = 0;
    while (std::ldexp(2.0, top + 1) <= options_.search_radius) ++top;
    Eigen::Vector3d T = best;
    for (int level = top; level >= 0; --level) T = descend(T, level);
    return cost(T, n, 0) < predictive_cost ? T : predictive;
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

  double rms_error(const Eigen::Vector3d& T) const { return std::sqrt(cost(T, points_.size(), -1)); }

  /// Affine registration around centre c: y = p + t + M (p - c), theta = (t, M row by row),
  /// damped Gauss-Newton from t = T, M = 0 as for the translation (J = dy/dtheta, 3 x 12).
  using Theta = Eigen::Matrix<double, 12, 1>;
  Eigen::Vector3d moved(const Theta& th, const Eigen::Vector3d& p, const Eigen::Vector3d& c) const {
    Eigen::Matrix3d M;
    M << th[3], th[4], th[5], th[6], th[7], th[8], th[9], th[10], th[11];
    return p + th.head<3>() + M * (p - c);
  }
  double linearize_affine(const Theta& th, const Eigen::Vector3d& c, Eigen::Matrix<double, 12, 12>* H, Theta* g) {
    double cost = 0;
    if (H) H->setZero();
    if (g) g->setZero();
    for (const Eigen::Vector3d& p : points_) {
      const Quadratic_model m = d2_.model(moved(th, p, c));
      if (m.value > registration_truncation) {
        cost += registration_truncation;
        continue;
      }
      cost += std::max(0.0, m.value);
      Eigen::Matrix<double, 3, 12> J = Eigen::Matrix<double, 3, 12>::Zero();
      J.block<3, 3>(0, 0).setIdentity();
      const Eigen::Vector3d q = p - c;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) J(i, 3 + 3 * i + j) = q[j];
      if (H) *H += J.transpose() * m.hessian * J;
      if (g) *g += J.transpose() * m.gradient;
    }
    return cost;
  }
  /// The affine map registering the block, from the translation T.
  Theta affine(const Eigen::Vector3d& T, const Eigen::Vector3d& c) {
    Theta th = Theta::Zero();
    th.head<3>() = T;
    Eigen::Matrix<double, 12, 12> H;
    Theta g;
    double cost = linearize_affine(th, c, &H, &g);
    double mu = 1e-3 * std::max(H.trace() / 12, 1e-9);
    for (int it = 0; it < options_.max_iterations; ++it) {
      bool accepted = false;
      for (int tries = 0; tries < 8 && !accepted; ++tries) {
        Theta t = (H + mu * Eigen::Matrix<double, 12, 12>::Identity()).ldlt().solve(-g);
        if (!t.allFinite()) break;
        const double trial = linearize_affine(th + t, c, nullptr, nullptr);
        if (trial < cost) {
          th += t;
          mu = std::max(mu / 3, 1e-12);
          accepted = true;
          if (t.norm() < 1e-5) return th;
          cost = linearize_affine(th, c, &H, &g);
        } else {
          mu = 10 * std::max(mu, 1e-6 * std::max(H.trace(), 1.0));
        }
      }
      if (!accepted) break;
    }
    return th;
  }
  /// The distances of the block's vertices moved by the affine map theta, truncated at 1 voxel.
  std::vector<double> errors_affine(const Theta& th, const Eigen::Vector3d& c) const {
    std::vector<double> e;
    for (const Eigen::Vector3d& p : points_)
      e.push_back(std::sqrt(std::min(registration_truncation, d2_.squared_distance(moved(th, p, c)))));
    return e;
  }

  /// The distances of the block's vertices moved by T, truncated at 1 voxel.
  std::vector<double> errors(const Eigen::Vector3d& T) const {
    std::vector<double> e;
    for (const Eigen::Vector3d& p : points_)
      e.push_back(std::sqrt(std::min(registration_truncation, d2_.squared_distance(p + T))));
    return e;
  }
  std::size_t size() const { return points_.size(); }

  static constexpr double static_vertex_bits = 7;

private:
  Squared_distance_approximant& d2_;
  const Motion_options& options_;
  std::vector<Eigen::Vector3d> points_;
};

/// The model bits of vertices predicted with errors `e` (Motion_estimation.h, 3.).
inline double residual_bits(const std::vector<double>& e, double normal_step) {
  double bits = 0;
  for (double x : e) bits += std::min(Block_registration::static_vertex_bits, 1 + 3 * std::log2(1 + x / normal_step));
  return bits;
}

/// A reference frame the motion is estimated against: the squared distance to its decoded
/// surface and, if given, a motion field whose vectors times `candidate_scale` are search
/// candidates (the previous P-frame's).
struct Motion_reference {
  Squared_distance_approximant* distance = nullptr;
  const std::map<Cell_key, Block_motion>* candidates = nullptr;
  double candidate_scale = 1;
};

/// Estimates the motion of every unit block (edge options.min_block_size) holding points, with
/// the octree split of the macroblocks and each leaf's mode, against one reference (a P-frame)
/// or two (a B-frame's previous and next one). `points` are the new frame's vertices (lattice
/// units), `units[i]` the unit block key of point i. Returns, per reference, the motions by
/// unit block key (the units of one leaf share them; Block_motion::size is the leaf's edge,
/// has_motion whether the leaf's mode uses that reference).
inline std::vector<std::map<Cell_key, Block_motion>> estimate_block_motion(
    const std::vector<Vec3>& points, const std::vector<Cell_key>& units,
    const std::vector<Motion_reference>& references, const Motion_options& options, const Motion_rate& rate = {}) {
  std::map<Cell_key, std::vector<std::uint32_t>> members;
  for (std::uint32_t i = 0; i < points.size(); ++i) members[units[i]].push_back(i);
  const std::size_t count = references.size();
  std::vector<std::map<Cell_key, Block_motion>> out(count);
  const unsigned b = options.min_block_size;
  if (std::all_of(references.begin(), references.end(), [](const Motion_reference& r) { return r.distance->empty(); })) {
    for (auto& field : out)
      for (const auto& m : members) field[m.first] = Block_motion{false, Eigen::Vector3d::Zero(), std::nullopt, 0, b};
    return out;
  }
  unsigned split_levels = 0;
  while ((b << split_levels) < options.block_size) ++split_levels;
  using Unit = std::array<std::uint32_t, 3>;
  auto motion_at = [](const std::map<Cell_key, Block_motion>& field, const Unit& u) -> const Block_motion* {
    const auto it = field.find(cell_key(u[0], u[1], u[2]));
    return it != field.end() && it->second.has_motion ? &it->second : nullptr;
  };
  // The vectors towards reference r chosen so far inside the current macroblock, by unit.
  std::array<std::map<Cell_key, Eigen::Vector3d>, 2> chosen;
  // The vectors towards reference r of the -x, -y, -z neighbours of unit o: in the earlier
  // macroblocks, or chosen for an already solved subtree of this one.
  auto neighbours = [&](const Unit& o, std::size_t r) {
    std::vector<Eigen::Vector3d> v;
    for (int a = 0; a < 3; ++a) {
      if (o[a] == 0) continue;
      Unit n = o;
      --n[a];
      if (const Block_motion* m = motion_at(out[r], n)) {
        v.push_back(m->translation);
      } else {
        const auto it = chosen[r].find(cell_key(n[0], n[1], n[2]));
        if (it != chosen[r].end()) v.push_back(it->second);
      }
    }
    return v;
  };
  using Parents = std::array<const Eigen::Vector3d*, 2>;
  struct Choice {
    double bits = 0;
    std::vector<std::pair<Cell_key, std::array<Block_motion, 2>>> units;
  };
  auto remember = [&](const Choice& c) {
    for (const auto& [unit, motion] : c.units)
      for (std::size_t r = 0; r < count; ++r) {
        if (motion[r].has_motion)
          chosen[r][unit] = motion[r].translation;
        else
          chosen[r].erase(unit);
      }
  };
  // Node of edge 2^level units at unit origin o holding `list` (unit keys, non-empty).
  auto solve = [&](auto& self, const Unit& o, unsigned level, const std::vector<Cell_key>& list,
                   const Parents& parents) -> Choice {
    std::vector<std::uint32_t> node_points;
    for (Cell_key u : list) node_points.insert(node_points.end(), members[u].begin(), members[u].end());
    // Each reference's alternatives: the translation and, on a leaf of 8^3 or more with at
    // least 12 vertices, an affine map (one flag bit for every such leaf with a vector towards
    // that reference; the matrix's entries priced as vector components in units of
    // motion_step over the leaf's edge).
    struct Alternative {
      bool usable = false;
      std::vector<double> errors;
      double motion_bits = 0;
      Eigen::Vector3d translation;
      std::optional<Eigen::Matrix3d> gradient;
    };
    std::array<std::array<Alternative, 2>, 2> alternatives;  // [reference][0 translation, 1 affine]
    std::array<double, 2> affine_flag{{0, 0}};
    std::array<Block_motion, 2> m;
    const double B = double(b << level);
    const Eigen::Vector3d centre(o[0] * double(b) + B / 2, o[1] * double(b) + B / 2, o[2] * double(b) + B / 2);
    for (std::size_t r = 0; r < count; ++r) {
      m[r].size = b << level;
      if (references[r].distance->empty()) continue;
      Block_registration registration(*references[r].distance, points, node_points, options);
      std::vector<Eigen::Vector3d> candidates = neighbours(o, r);
      Eigen::Vector3d predicted = Eigen::Vector3d::Zero();  // what the motion coder predicts from
      if (!candidates.empty()) {
        for (int a = 0; a < 3; ++a) {
          std::vector<double> c;
          for (const auto& v : candidates) c.push_back(v[a]);
          std::sort(c.begin(), c.end());
          predicted[a] = c.size() == 2 ? 0.5 * (c[0] + c[1]) : c[c.size() / 2];
        }
      }
      if (parents[r]) candidates.push_back(*parents[r]);
      if (references[r].candidates) {
        const std::uint32_t half = level > 0 ? 1u << (level - 1) : 0;
        for (const Unit& u : {o, Unit{{o[0] + half, o[1] + half, o[2] + half}}})
          if (const Block_motion* c = motion_at(*references[r].candidates, u))
            candidates.push_back(references[r].candidate_scale * c->translation);
      }
      m[r].translation = registration.gauss_newton(registration.integer_search(candidates));
      m[r].rms_error = registration.rms_error(m[r].translation);
      Alternative& t = alternatives[r][0];
      t.usable = m[r].rms_error <= options.max_registration_error;
      t.errors = registration.errors(m[r].translation);
      t.translation = m[r].translation;
      for (int a = 0; a < 3; ++a)
        t.motion_bits += 1 + 2 * std::log2(1 + std::abs(t.translation[a] - predicted[a]) / rate.motion_step);
      if (!options.affine_motion || level == 0 || !t.usable || node_points.size() < 12) continue;
      affine_flag[r] = 1;
      const Block_registration::Theta th = registration.affine(m[r].translation, centre);
      Alternative& a = alternatives[r][1];
      a.errors = registration.errors_affine(th, centre);
      double square = 0;
      for (double x : a.errors) square += x * x;
      a.usable = std::sqrt(square / double(a.errors.size())) <= options.max_registration_error;
      for (int k = 0; k < 3; ++k)
        a.motion_bits += 1 + 2 * std::log2(1 + std::abs(th[k] - predicted[k]) / rate.motion_step);
      for (int k = 3; k < 12; ++k) a.motion_bits += 1 + 2 * std::log2(1 + std::abs(th[k]) * B / rate.motion_step);
      a.translation = th.head<3>();
      Eigen::Matrix3d M;
      M << th[3], th[4], th[5], th[6], th[7], th[8], th[9], th[10], th[11];
      a.gradient = M;
    }
    // The modes: bit r of `mode` set = predicted from reference r; 0 = static; bit r of
    // `affine` set = by reference r's affine alternative. First the modes by translations,
    // then, with the affine flag bits of the best one's references added to it, those using an
    // affine map (so a flag bit never makes a translated block static: a P-frame's choice is
    // that of version 7).
    const double flags = double(count);
    double best_bits = flags + Block_registration::static_vertex_bits * double(node_points.size());
    unsigned best_mode = 0, best_affine = 0;
    auto consider = [&](unsigned mode, unsigned affine) {
      auto chosen_of = [&](std::size_t r) -> const Alternative& { return alternatives[r][(affine >> r) & 1u]; };
      if (((mode & 1) && !chosen_of(0).usable) || ((mode & 2) && !chosen_of(1).usable)) return;
      std::vector<double> e = chosen_of(mode == 2).errors;
      if (mode == 3)
        for (std::size_t p = 0; p < e.size(); ++p) {
          const double e1 = chosen_of(1).errors[p];
          e[p] = 0.5 * std::sqrt(e[p] * e[p] + e1 * e1);
        }
      double bits = flags + residual_bits(e, rate.normal_step);
      for (std::size_t r = 0; r < count; ++r)
        if ((mode >> r) & 1u) bits += chosen_of(r).motion_bits + (affine != 0 ? affine_flag[r] : 0);
      if (bits < best_bits) std::tie(best_bits, best_mode, best_affine) = std::make_tuple(bits, mode, affine);
    };
    for (unsigned mode = 1; mode < (1u << count); ++mode) consider(mode, 0);
    for (std::size_t r = 0; r < count; ++r)
      if ((best_mode >> r) & 1u) best_bits += affine_flag[r];
    for (unsigned mode = 1; mode < (1u << count); ++mode)
      for (unsigned affine = 1; affine < (1u << count); ++affine)
        if ((affine & ~mode) == 0) consider(mode, affine);
    for (std::size_t r = 0; r < count; ++r) {
      m[r].has_motion = (best_mode >> r) & 1u;
      if (!m[r].has_motion) continue;
      const Alternative& chosen = alternatives[r][(best_affine >> r) & 1u];
      m[r].translation = chosen.translation;
      m[r].gradient = chosen.gradient;
    }
    const bool splittable = level > 0 && list.size() > 1;
    Choice leaf;
    leaf.bits = best_bits + (splittable ? 1 : 0);
    for (Cell_key u : list) leaf.units.emplace_back(u, m);
    if (!splittable) {
      remember(leaf);
      return leaf;
    }
    std::array<std::vector<Cell_key>, 8> children;
    for (Cell_key k : list) {
      const auto u = cell_origin(k);
      unsigned c = 0;
      for (int a = 0; a < 3; ++a) c |= ((u[a] - o[a]) >> (level - 1) & 1u) << a;
      children[c].push_back(k);
    }
    const Parents child_parents{{count > 0 ? &m[0].translation : nullptr, count > 1 ? &m[1].translation : nullptr}};
    Choice split;
    split.bits = 1;
    for (unsigned c = 0; c < 8 && split.bits < leaf.bits; ++c) {
      if (children[c].empty()) continue;
      Unit child = o;
      for (int a = 0; a < 3; ++a) child[a] += ((c >> a) & 1u) << (level - 1);
      Choice ch = self(self, child, level - 1, children[c], child_parents);
      split.bits += ch.bits;
      split.units.insert(split.units.end(), ch.units.begin(), ch.units.end());
    }
    const Choice& best = split.bits < leaf.bits ? split : leaf;
    remember(best);
    return best;
  };
  std::map<Cell_key, std::vector<Cell_key>> macroblocks;  // raster order: the -x, -y, -z ones first
  for (const auto& m : members) {
    const auto u = cell_origin(m.first);
    macroblocks[cell_key(u[0] >> split_levels, u[1] >> split_levels, u[2] >> split_levels)].push_back(m.first);
  }
  for (const auto& [key, list] : macroblocks) {
    Unit o = cell_origin(key);
    for (auto& c : o) c <<= split_levels;
    for (auto& [unit, motion] : solve(solve, o, split_levels, list, Parents{{nullptr, nullptr}}).units)
      for (std::size_t r = 0; r < count; ++r) out[r][unit] = motion[r];
    for (auto& c : chosen) c.clear();
  }
  return out;
}

/// The same against one reference, `previous`, with `previous_field` (if given) the previous
/// frame's motions as search candidates.
inline std::map<Cell_key, Block_motion> estimate_block_motion(
    const std::vector<Vec3>& points, const std::vector<Cell_key>& units, Squared_distance_approximant& previous,
    const Motion_options& options, const std::map<Cell_key, Block_motion>* previous_field = nullptr,
    const Motion_rate& rate = {}) {
  return estimate_block_motion(points, units, {Motion_reference{&previous, previous_field, 1}}, options, rate).front();
}

}  // namespace internal
}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
