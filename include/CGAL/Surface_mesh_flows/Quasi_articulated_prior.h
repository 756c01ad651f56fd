// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_QUASI_ARTICULATED_PRIOR_H
#define CGAL_SURFACE_MESH_FLOWS_QUASI_ARTICULATED_PRIOR_H

#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>
#include <CGAL/Surface_mesh_flows/Part_segmentation.h>
#include <CGAL/Surface_mesh_flows/Quasi_rigid_prior.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Surface_mesh_flows {

/// Penalties of the quasi-articulated prior; a penalty < 1 makes that motion cheaper. The text
/// asks for rigid < articulated < 1 (rigid motion favoured over articulated over non-rigid).
struct Quasi_articulated_penalties {
  double rigid = 1e-3;        ///< lambda: global translations and rotations (text: 5e-3 .. 5e-4)
  double articulated = 1e-2;  ///< mu of the joints of the root's children (depth 1)
  /// Hierarchical form: the joints of depth d get mu_d = articulated * level_factor^(d-1),
  /// capped at 1. With 10 the penalties fall by 10 per level from the leaves towards the root
  /// (the text's choice: global motions are favoured over local ones); 1 = one penalty for all.
  double level_factor = 1;
};

/// Quasi-articulated prior (SPEC 2.2, text 3.4.3.2, eq. 3.16-3.18).
///
/// Spaces, all in the mass inner product <u,v> = sum_i M_ii u_i . v_i:
/// - V_0 = R: global rigid motions (translations, rotations about the centroid), projection
///   Pi_R from `Rigid_motion_projections` with the lumped masses as weights;
/// - for each non-root part k, its joint rotations  J_k = { s_k(i) omega x (x_i - c_k) },
///   s_k = the subtree weights of `Part_segmentation` (blended near the joints, so every field
///   of the space is continuous across parts);
/// - V_A = R + sum_k J_k: the articulated motions. Restricted to the vertices of one part outside
///   the blending bands, V_A is exactly the span of the root's rigid motions and the rotations
///   about the joints of k and of all its ancestors (SPEC's reading of eq. 3.16).
/// The joints are orthogonalized one at a time in breadth-first order of the tree (the
/// recursive construction of eq. 3.16, Pi_Ak = Pi_A(pred k) + Pi_Rk (Id - Pi_A(pred k))):
/// U_k = the part of J_k orthogonal to R and to the joints before k, so that
///   V_A = R (+) U_k1 (+) U_k2 (+) ...   (mutually orthogonal), N = the complement of V_A, and
///   L    = lambda Pi_R + sum_k mu_k Pi_Uk + (Id - Pi_A)
///   L^-1 = (1/lambda) Pi_R + sum_k (1/mu_k) Pi_Uk + (Id - Pi_A)                (eq. 3.18)
/// Both are exact, self-adjoint and positive-definite; with all penalties 1, L = Id; with one
/// part, L is the quasi-rigid prior with penalties (lambda, lambda, 1). The velocity of an
/// articulated motion a is (1/lambda) Pi_R a + (1/mu) (a - Pi_R a) when all mu_k = mu.
/// Differences from the text, and why: one global articulated space with blended joint
/// rotations instead of per-part projections mixed by the part weights, so that ML has a closed
/// form (implicit matrix-free steps work) and the velocity is continuous across joints; the
/// non-rigid rest has one penalty (1) as in the text.
///
/// A model of `FlowPrior` with `apply()` (no sparse matrix: implicit steps run matrix-free) and
/// `move()` (explicit steps apply the global rigid part exactly, the joint rotations linearly).
/// Cost: `update()` O(m (P + S)) with m = 3 (K-1) joint unknowns and S = total support of the
/// subtree weights (about P times the tree depth), plus an m x m Cholesky factorization; each
/// application O(P + S + m^2).
class Quasi_articulated_prior {
public:
  explicit Quasi_articulated_prior(Part_segmentation segmentation,
                                   Quasi_articulated_penalties penalties = {})
      : segmentation_(std::move(segmentation)), penalties_(penalties) {
    if (!(penalties.rigid > 0 && penalties.articulated > 0 && penalties.level_factor > 0))
      throw Invalid_input("quasi-articulated prior: penalties and level factor must be positive");
    for (int k : segmentation_.breadth_first_order())
      if (k != segmentation_.root()) joint_parts_.push_back(k);
    joint_factors_.resize(3 * joint_count());
    inverse_joint_factors_.resize(3 * joint_count());
    for (Eigen::Index a = 0; a < joint_factors_.size(); ++a) {
      const double mu = part_penalty(joint_parts_[static_cast<std::size_t>(a / 3)]);
      joint_factors_(a) = mu - 1;
      inverse_joint_factors_(a) = 1 / mu - 1;
    }
  }

  void update(const Discrete_geometry& g) {
    if (g.number_of_vertices() != segmentation_.number_of_vertices())
      throw Invalid_input("quasi-articulated prior: the segmentation has " +
                          std::to_string(segmentation_.number_of_vertices()) +
                          " vertices but the mesh has " + std::to_string(g.number_of_vertices()));
    rigid_motion_.update(g);
    joints_.clear();
    for (int k : joint_parts_) joints_.push_back(segmentation_.joint(k, g.positions()));
    const Eigen::Index m = 3 * static_cast<Eigen::Index>(joint_parts_.size());
    if (m == 0) return;
    // Gram matrix of the joint rotations made orthogonal to R: G_ab = <(Id-Pi_R) f_a, f_b>.
    Eigen::MatrixXd gram(m, m);
    for (Eigen::Index a = 0; a < m; ++a) {
      const Vertex_matrix f = joint_field(g, Vector::Unit(m, a));
      gram.col(a) = moments(g, f - projections().rigid(f));
    }
    gram = 0.5 * (gram + gram.transpose()).eval();
    cholesky_.compute(gram);
    for (Eigen::Index a = 0; a < m; ++a)  // a joint whose rotations R already spans
      if (cholesky_.info() != Eigen::Success ||
          !(cholesky_.matrixLLT()(a, a) > 1e-7 * std::sqrt(gram(a, a))))
        throw Invalid_input("quasi-articulated prior: the rotations about the joint of the part "
                            "with label " +
                            std::to_string(segmentation_.label_of_part(joint_parts_[a / 3])) +
                            " are degenerate (no independent motion)");
  }

  /// out = L^-1 M^-1 dE
  void apply_inverse(const Discrete_geometry& g, const Vertex_matrix& dE, Vertex_matrix& out) const {
    out = combine(g, g.mass().cwiseInverse().asDiagonal() * dE, 1.0 / penalties_.rigid,
                  inverse_joint_factors_);
  }
  /// out = M L v
  void apply(const Discrete_geometry& g, const Vertex_matrix& v, Vertex_matrix& out) const {
    out = g.mass().asDiagonal() * combine(g, v, penalties_.rigid, joint_factors_);
  }

  /// Pi_A v: the M-orthogonal projection onto the articulated motions V_A.
  Vertex_matrix articulated_projection(const Discrete_geometry& g, const Vertex_matrix& v) const {
    const Vertex_matrix rigid = projections().rigid(v);
    return rigid + joint_component(g, v - rigid, Vector::Ones(3 * joint_count()));
  }
  /// The field s_k(i) omega x (x_i - c_k): part k's subtree rotating about its joint with
  /// angular velocity omega, blended into its parent across the band (k not the root).
  Vertex_matrix joint_rotation_field(const Discrete_geometry& g, int part,
                                     const Eigen::RowVector3d& omega) const {
    const auto it = std::find(joint_parts_.begin(), joint_parts_.end(), part);
    if (it == joint_parts_.end())
      throw Invalid_input("quasi-articulated prior: part " + std::to_string(part) +
                          " is not a non-root part");
    Vector a = Vector::Zero(3 * joint_count());
    a.segment<3>(3 * (it - joint_parts_.begin())) = omega.transpose();
    return joint_field(g, a);
  }

  /// mu_k of a non-root part: articulated * level_factor^(depth - 1), capped at 1.
  double part_penalty(int part) const {
    return std::min(1.0, penalties_.articulated *
                             std::pow(penalties_.level_factor, segmentation_.depth(part) - 1));
  }
  const Part_segmentation& segmentation() const { return segmentation_; }
  /// X' for the velocity v over dt (explicit steps), with the rigid part of v applied as an
  /// exact rigid motion and the rest linearly: `Quasi_rigid_prior::move()`.
  void move(const Vertex_matrix& X, const Vertex_matrix& v, double dt, Vertex_matrix& out) const {
    rigid_motion_.move(X, v, dt, out);
  }

  const Rigid_motion_projections& projections() const { return rigid_motion_.projections(); }
  const Quasi_articulated_penalties& penalties() const { return penalties_; }

private:
  Eigen::Index joint_count() const { return static_cast<Eigen::Index>(joint_parts_.size()); }

  // sum_j s_kj(i) a_j x (x_i - c_kj), a = the stacked angular velocities of the joints.
  Vertex_matrix joint_field(const Discrete_geometry& g, const Vector& a) const {
    const Vertex_matrix& X = g.positions();
    Vertex_matrix out = Vertex_matrix::Zero(X.rows(), 3);
    for (std::size_t j = 0; j < joint_parts_.size(); ++j) {
      const Eigen::RowVector3d omega = a.segment<3>(3 * static_cast<Eigen::Index>(j)).transpose();
      for (Sparse_matrix::InnerIterator it(segmentation_.subtree_weights(), joint_parts_[j]); it; ++it)
        out.row(it.row()) += it.value() * omega.cross(X.row(it.row()) - joints_[j]);
    }
    return out;
  }
  // The adjoint: y_j = sum_i M_ii s_kj(i) (x_i - c_kj) x v_i = <joint fields of j, v>.
  Vector moments(const Discrete_geometry& g, const Vertex_matrix& v) const {
    const Vertex_matrix& X = g.positions();
    Vector y = Vector::Zero(3 * joint_count());
    for (std::size_t j = 0; j < joint_parts_.size(); ++j)
      for (Sparse_matrix::InnerIterator it(segmentation_.subtree_weights(), joint_parts_[j]); it; ++it)
        y.segment<3>(3 * static_cast<Eigen::Index>(j)) +=
            (g.mass()(it.row()) * it.value() * (X.row(it.row()) - joints_[j]).cross(v.row(it.row())))
                .transpose();
    return y;
  }
  // sum_k c_k Pi_Uk n for a field n orthogonal to R: with Gram = L L^T the orthonormal basis of
  // sum_k U_k is Q = (Id-Pi_R) F L^-T, so the sum is (Id-Pi_R) F L^-T diag(c) L^-1 F^T M n.
  Vertex_matrix joint_component(const Discrete_geometry& g, const Vertex_matrix& n,
                                const Vector& c) const {
    if (joint_count() == 0) return Vertex_matrix::Zero(n.rows(), 3);
    const Vector coefficients = cholesky_.matrixU().solve(
        Vector(c.cwiseProduct(cholesky_.matrixL().solve(moments(g, n)))));
    const Vertex_matrix f = joint_field(g, coefficients);
    return f - projections().rigid(f);
  }
  // v + (rigid_factor - 1) Pi_R v + sum_k c_k Pi_Uk v (c_k = mu_k - 1 or 1/mu_k - 1).
  Vertex_matrix combine(const Discrete_geometry& g, const Vertex_matrix& v, double rigid_factor,
                        const Vector& joint_factors) const {
    const Vertex_matrix rigid = projections().rigid(v);
    return v + (rigid_factor - 1) * rigid + joint_component(g, v - rigid, joint_factors);
  }

  Part_segmentation segmentation_;
  Quasi_articulated_penalties penalties_;
  std::vector<int> joint_parts_;  // non-root parts, breadth-first
  Vector joint_factors_, inverse_joint_factors_;  // mu_k - 1 and 1/mu_k - 1, 3 per joint
  Quasi_rigid_prior rigid_motion_;  // Pi_R, and move() with the rigid part exact
  std::vector<Eigen::RowVector3d> joints_;
  Eigen::LLT<Eigen::MatrixXd> cholesky_;
};

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
