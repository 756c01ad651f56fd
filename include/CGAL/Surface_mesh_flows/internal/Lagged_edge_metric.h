// SPDX-License-Identifier: LGPL-3.0-or-later
// The sparse SPD metric of the isometric priors, factored with a reused symbolic analysis and a
// lagged numeric factorization that follows rigid motions exactly; and the rigid amplification
// both priors add on top of it.
#ifndef CGAL_SURFACE_MESH_FLOWS_INTERNAL_LAGGED_EDGE_METRIC_H
#define CGAL_SURFACE_MESH_FLOWS_INTERNAL_LAGGED_EDGE_METRIC_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>
#include <CGAL/Surface_mesh_flows/Rigid_motion_projections.h>
#include <CGAL/Surface_mesh_flows/internal/Rigid_fit.h>
#include <CGAL/Surface_mesh_flows/internal/Sparse_cholesky.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

namespace CGAL {
namespace Surface_mesh_flows {
namespace internal {

/// The metric ML = diag(m) (x) Id3 + sum_e c_e [d_e d_e^T on the (i,i),(j,j) blocks, -d_e d_e^T
/// on (i,j),(j,i)] of N vertices on interleaved coordinates (row 3i+c), d_e = x_i - x_j.
/// Factored at a reference state X_f and used, at a later state X, as
///   A = R ML(X_f) R^T      (R: block-diagonal rotation of the rigid fit from X_f to X)
/// which is exactly ML(X) after a rigid motion (ML(R X + t) = R ML(X) R^T) and SPD always.
/// `needs_factorization(X)` is true when the structure is new or, after removing the rigid fit,
/// the edge vectors moved by more than `tolerance` times their lengths (root mean square);
/// 0 refactors every time.
/// The symbolic analysis (ordering, elimination tree) is done once per structure; a refactor
/// is numeric only. Optionally the trailing block A_II (vertices >= `split`) is factored too
/// (the volumetric prior eliminates its interior with it).
/// \tparam Solver an Eigen sparse solver for SPD matrices with `analyzePattern`, `factorize`
///         and `solve` (`Sparse_cholesky`; ConjugateGradient for the PCG of the text)
template <class Solver = Sparse_cholesky>
class Lagged_edge_metric {
public:

  /// A new structure: N vertices, the edges, and the first vertex of the trailing block (N: none).
  void set_structure(Eigen::Index N, std::vector<std::pair<int, int>> edges, Eigen::Index split) {
    N_ = N;
    split_ = split;
    edges_ = std::move(edges);
    full_ = std::make_shared<Solver>();
    interior_ = std::make_shared<Solver>();
    analyzed_ = false;
    reference_.resize(0, 3);
  }
  const std::vector<std::pair<int, int>>& edges() const { return edges_; }
  Eigen::Index number_of_vertices() const { return N_; }
  Eigen::Index split() const { return split_; }
  int factorizations() const { return factorizations_; }

  /// sqrt(mean_e |R d_e(X_f) - d_e(X)|^2 / |d_e(X_f)|^2) over the edges, R from the rigid fit
  /// (mass weights w): the relative change of the edge vectors that the rotation does not
  /// explain. A mean rather than a maximum: a few stale edges change the metric little (it stays
  /// SPD), while on a fine mesh some edge always moves by a good share of its short length.
  double deviation(const Vertex_matrix& X, const Vector& w) const {
    if (reference_.rows() != X.rows()) return std::numeric_limits<double>::infinity();
    const Rigid_fit fit(reference_, X, w);
    double sum = 0;
    for (const auto& [i, j] : edges_) {
      const Eigen::RowVector3d d0 = reference_.row(i) - reference_.row(j);
      const Eigen::RowVector3d d = X.row(i) - X.row(j);
      sum += (d0 * fit.rotation.transpose() - d).squaredNorm() / d0.squaredNorm();
    }
    return std::sqrt(sum / double(std::max<std::size_t>(1, edges_.size())));
  }
  bool needs_factorization(const Vertex_matrix& X, const Vector& w, double tolerance) const {
    return !(tolerance > 0) || deviation(X, w) > tolerance;
  }

  /// Assembles ML at X (edge coefficients c, masses m) and factors it (numerically only when the
  /// structure was analyzed before).
  void factor(const Vertex_matrix& X, const Vector& c, const Vector& m) {
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(3 * std::size_t(N_) + 36 * edges_.size());
    for (Eigen::Index i = 0; i < N_; ++i)
      for (int a = 0; a < 3; ++a) t.emplace_back(3 * i + a, 3 * i + a, m(i));
    for (std::size_t e = 0; e < edges_.size(); ++e) {
      const auto [i, j] = edges_[e];
      const Eigen::Vector3d d = (X.row(i) - X.row(j)).transpose();
      const Eigen::Matrix3d B = c(Eigen::Index(e)) * d * d.transpose();
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
          t.emplace_back(3 * i + a, 3 * i + b, B(a, b));
          t.emplace_back(3 * j + a, 3 * j + b, B(a, b));
          t.emplace_back(3 * i + a, 3 * j + b, -B(a, b));
          t.emplace_back(3 * j + a, 3 * i + b, -B(a, b));
        }
    }
    matrix_.resize(3 * N_, 3 * N_);
    matrix_.setFromTriplets(t.begin(), t.end());
    const Eigen::Index I = 3 * (N_ - split_);
    if (I > 0) interior_matrix_ = matrix_.bottomRightCorner(I, I);
    if (!analyzed_) {
      full_->analyzePattern(matrix_);
      if (I > 0) interior_->analyzePattern(interior_matrix_);
      analyzed_ = true;
    }
    full_->factorize(matrix_);
    if (full_->info() != Eigen::Success) throw std::runtime_error("isometric prior: the factorization of ML failed");
    if (I > 0) {
      interior_->factorize(interior_matrix_);
      if (interior_->info() != Eigen::Success)
        throw std::runtime_error("isometric prior: the factorization of the interior block failed");
    }
    reference_ = X;
    fit_ = Rigid_fit();
    ++factorizations_;
  }

  /// Follows the state X: the rotation of the rigid fit from the factored state.
  void track(const Vertex_matrix& X, const Vector& w) {
    fit_ = X.rows() == reference_.rows() ? Rigid_fit(reference_, X, w) : Rigid_fit();
  }
  const Eigen::Matrix3d& rotation() const { return fit_.rotation; }
  /// ML at the factored state (for tests and `metric_matrix`-like uses).
  const Sparse_matrix& factored_matrix() const { return matrix_; }

  // The operator A = R ML(X_f) R^T on fields of rows [first, first + rows) (P x 3 views).
  /// A v for a field on all N vertices.
  Vertex_matrix multiply(const Vertex_matrix& v) const { return rotated(times(matrix_, unrotated(v))); }
  /// A^-1 b for a covector on all N vertices.
  Vertex_matrix solve(const Vertex_matrix& b) const { return rotated(solved(*full_, unrotated(b))); }
  /// A_II^-1 b for a covector on the trailing vertices.
  Vertex_matrix solve_interior(const Vertex_matrix& b) const { return rotated(solved(*interior_, unrotated(b))); }

private:
  Vertex_matrix rotated(const Vertex_matrix& v) const { return v * fit_.rotation.transpose(); }
  Vertex_matrix unrotated(const Vertex_matrix& v) const { return v * fit_.rotation; }
  static Vertex_matrix times(const Sparse_matrix& A, const Vertex_matrix& v) {
    Vertex_matrix out(v.rows(), 3);
    Eigen::Map<Vector>(out.data(), out.size()) = A * Eigen::Map<const Vector>(v.data(), v.size());
    return out;
  }
  static Vertex_matrix solved(const Solver& s, const Vertex_matrix& b) {
    Vertex_matrix out(b.rows(), 3);
    Eigen::Map<Vector>(out.data(), out.size()) = s.solve(Eigen::Map<const Vector>(b.data(), b.size()));
    if (!out.allFinite()) throw std::runtime_error("isometric prior: the solve of ML G = dE failed");
    return out;
  }

  Eigen::Index N_ = 0, split_ = 0;
  std::vector<std::pair<int, int>> edges_;
  Sparse_matrix matrix_, interior_matrix_;
  std::shared_ptr<Solver> full_, interior_;  // Eigen solvers are not copyable
  bool analyzed_ = false;
  Vertex_matrix reference_;
  Rigid_fit fit_;
  int factorizations_ = 0;
};

/// Rigid motions made cheaper on top of an SPD operator A (velocities to covectors, P x 3):
///   G = A^-1 + (1/lR - 1) Pi_R M^-1,   G^-1 = A - AU (C^-1 + U^T A U)^-1 (AU)^T   (Woodbury)
/// with U the 6 rigid fields (translations, rotations about the weighted centroid) of the
/// state, C = (1/lR - 1) (U^T M U)^-1. Pi_R M^-1 = U (U^T M U)^-1 U^T is symmetric positive
/// semi-definite, so G is SPD for 0 < lR <= 1. When A maps rigid fields u to M u (the edge term
/// vanishes on them, as on the surface), G^-1 = A + (lR - 1) M Pi_R: rigid motions cost lR times
/// their L2 norm and the rest is untouched, as in the quasi-rigid prior (SPEC 2.1).
/// Cost: 6 applications of A per `reset`, O(P) per application beyond A itself.
class Rigid_amplification {
public:
  /// `apply_A(v)` = A v; P x 3 fields on the weighted vertices (weights w, positions X).
  template <class ApplyA>
  void reset(const Vertex_matrix& X, const Vector& w, double rigid_penalty, ApplyA&& apply_A) {
    penalty_ = rigid_penalty;
    if (!(penalty_ < 1)) return;
    const Rigid_motion_projections P(X, w);
    for (int k = 0; k < 6; ++k) {
      Eigen::RowVector3d e = Eigen::RowVector3d::Zero();
      e(k % 3) = 1;
      U_[k] = k < 3 ? P.translation_field(e) : P.rotation_field(e);
    }
    Eigen::Matrix<double, 6, 6> K, UAU;
    for (int k = 0; k < 6; ++k) AU_[k] = apply_A(U_[k]);
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b < 6; ++b) {
        K(a, b) = (U_[a].array() * (w.asDiagonal() * U_[b]).array()).sum();
        UAU(a, b) = (U_[a].array() * AU_[b].array()).sum();
      }
    const double c = 1.0 / penalty_ - 1;
    K_inverse_ = K.inverse();
    const Eigen::Matrix<double, 6, 6> inner = K / c + 0.5 * (UAU + UAU.transpose());
    inner_.compute(inner);
  }
  bool active() const { return penalty_ < 1; }

  /// out = A^-1 b + (1/lR - 1) U K^-1 U^T b, given A^-1 b.
  void add_to_inverse(const Vertex_matrix& b, Vertex_matrix& A_inverse_b) const {
    if (!active()) return;
    const Eigen::Matrix<double, 6, 1> y = (1.0 / penalty_ - 1) * K_inverse_ * dots(U_, b);
    for (int k = 0; k < 6; ++k) A_inverse_b += y(k) * U_[k];
  }
  /// out = A v - AU (C^-1 + U^T A U)^-1 (AU)^T v, given A v.
  void add_to_metric(const Vertex_matrix& v, Vertex_matrix& A_v) const {
    if (!active()) return;
    const Eigen::Matrix<double, 6, 1> y = inner_.solve(dots(AU_, v));
    for (int k = 0; k < 6; ++k) A_v -= y(k) * AU_[k];
  }

private:
  static Eigen::Matrix<double, 6, 1> dots(const Vertex_matrix (&F)[6], const Vertex_matrix& v) {
    Eigen::Matrix<double, 6, 1> y;
    for (int k = 0; k < 6; ++k) y(k) = (F[k].array() * v.array()).sum();
    return y;
  }
  double penalty_ = 1;
  Vertex_matrix U_[6], AU_[6];
  Eigen::Matrix<double, 6, 6> K_inverse_;
  Eigen::LDLT<Eigen::Matrix<double, 6, 6>> inner_;
};

}  // namespace internal
}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
