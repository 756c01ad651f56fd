// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_RIGID_SOBOLEV_PRIOR_H
#define CGAL_SURFACE_MESH_FLOWS_RIGID_SOBOLEV_PRIOR_H

#include <CGAL/Surface_mesh_flows/Quasi_rigid_prior.h>
#include <CGAL/Surface_mesh_flows/Sobolev_prior.h>

#include <Eigen/LU>

namespace CGAL {
namespace Surface_mesh_flows {

/// Rigid + H1 prior, "as rigid as possible, smooth" (SPEC 2.5, text 4.3.1): with Pi_R the
/// M-orthogonal projection onto rigid motions (translations and rotations about the centroid),
/// Q = Id - Pi_R and S = M - lambda L_d (+ mu L_d M^-1 L_d, the higher order of `Sobolev_prior`),
///   ||u||_L^2 = lR ||Pi_R u||_M^2 + (Q u)^T S (Q u)
///   ML = lR M Pi_R + Q^T S Q,          Q^T = M Q M^-1  (so Q^T costs O(P))
/// The operator is block-diagonal over range(Pi_R) and its M-orthogonal complement N, so
///   (ML)^-1 dE = (1/lR) Pi_R g + n,   g = M^-1 dE,
/// where n is the solution in N of S n = M Q g (Galerkin: Q^T S n = Q^T dE, n in N). It is
/// computed as n = S^-1 M (Q g + rho) with the rigid field rho (6 unknowns) that makes Pi_R n = 0;
/// S^-1 M rho is precomputed (S^-1 M t = t for translations, since L_d 1 = 0; rotations need
/// S^-1 M (X - c), three solves per update). Rigid fields move exactly 1/lR faster; the rest
/// is smoothed like the H1 prior. (Solving S n = M Q g and projecting n onto N afterwards costs
/// the same but is not the inverse of this ML.) Once the rigid component has vanished,
/// `Sobolev_prior` alone gives the same smoothing.
///
/// A model of `FlowPrior` with `apply()` (implicit steps run matrix-free CG) and `move()`
/// (explicit steps apply the rigid part exactly). `update()` factors S once (one sparse
/// Cholesky) and solves 3 columns; each application is 3 triangular solve pairs plus O(P).
/// \tparam SolverTraits a CGAL sparse solver traits for SPD systems (default `internal::Sparse_cholesky`)
template <class SolverTraits = internal::Default_symmetric_solver>
class Rigid_sobolev_prior {
public:
  /// \param rigid_penalty lR (> 0; < 1 favours rigid motion)
  /// \param lambda, mu, scale the H1 (and higher-order) weights, as in `Sobolev_prior`
  explicit Rigid_sobolev_prior(double rigid_penalty = 1e-3, double lambda = 1e-2, double mu = 0,
                               Sobolev_scale scale = Sobolev_scale::relative_to_area,
                               SolverTraits solver = SolverTraits())
      : rigid_penalty_(rigid_penalty), sobolev_(lambda, mu, scale, std::move(solver)) {
    if (!(rigid_penalty > 0)) throw Invalid_input("rigid + H1 prior: the rigid penalty must be positive");
  }

  /// The H1 part's `Sobolev_prior::set_refactorization_tolerance()` (0: factor S at every update).
  void set_refactorization_tolerance(double tolerance) { sobolev_.set_refactorization_tolerance(tolerance); }

  void update(const Discrete_geometry& g) {
    rigid_motion_.update(g);
    sobolev_.update(g);
    const Vertex_matrix r = g.positions().rowwise() - projections().center();
    sobolev_.apply_inverse(g, g.mass().asDiagonal() * r, smoothed_radii_);
    // Columns: the rigid motion (translation_of, angular_velocity_of) of S^-1 M rho for the
    // six unit rigid fields rho.
    Eigen::Matrix<double, 6, 6> constraint;
    for (int a = 0; a < 6; ++a) {
      Eigen::Matrix<double, 6, 1> unit = Eigen::Matrix<double, 6, 1>::Unit(a);
      constraint.col(a) = rigid_coordinates(smoothed_rigid_field(unit));
    }
    constraint_.compute(constraint);
  }

  /// out = L^-1 M^-1 dE
  void apply_inverse(const Discrete_geometry& g, const Vertex_matrix& dE, Vertex_matrix& out) const {
    const Vertex_matrix v = g.mass().cwiseInverse().asDiagonal() * dE;
    const Vertex_matrix rigid = projections().rigid(v);
    Vertex_matrix n;
    sobolev_.apply_inverse(g, g.mass().asDiagonal() * (v - rigid), n);
    n += smoothed_rigid_field(constraint_.solve(-rigid_coordinates(n)));
    out = rigid / rigid_penalty_ + n;
  }
  /// out = ML v = lR M Pi_R v + Q^T S Q v
  void apply(const Discrete_geometry& g, const Vertex_matrix& v, Vertex_matrix& out) const {
    const Vertex_matrix rigid = projections().rigid(v);
    Vertex_matrix Sn;
    sobolev_.apply(g, v - rigid, Sn);
    out = rigid_penalty_ * (g.mass().asDiagonal() * rigid) + Sn -
          g.mass().asDiagonal() * projections().rigid(g.mass().cwiseInverse().asDiagonal() * Sn);
  }

  /// X' for the velocity v over dt (explicit steps), with the rigid part of v applied as an
  /// exact rigid motion and the rest linearly: `Quasi_rigid_prior::move()`.
  void move(const Vertex_matrix& X, const Vertex_matrix& v, double dt, Vertex_matrix& out) const {
    rigid_motion_.move(X, v, dt, out);
  }

  const Rigid_motion_projections& projections() const { return rigid_motion_.projections(); }
  double rigid_penalty() const { return rigid_penalty_; }

private:
  // (t, omega) of the rigid part Pi_R v.
  Eigen::Matrix<double, 6, 1> rigid_coordinates(const Vertex_matrix& v) const {
    Eigen::Matrix<double, 6, 1> x;
    x << projections().translation_of(v).transpose(), projections().angular_velocity_of(v).transpose();
    return x;
  }
  // S^-1 M (t + omega x (x_i - c)) = t + omega x (S^-1 M (X - c))_i.
  Vertex_matrix smoothed_rigid_field(const Eigen::Matrix<double, 6, 1>& x) const {
    const Eigen::RowVector3d t = x.head<3>().transpose(), omega = x.tail<3>().transpose();
    Vertex_matrix out(smoothed_radii_.rows(), 3);
    for (Eigen::Index i = 0; i < out.rows(); ++i) out.row(i) = t + omega.cross(smoothed_radii_.row(i));
    return out;
  }

  double rigid_penalty_;
  Sobolev_prior<SolverTraits> sobolev_;
  Quasi_rigid_prior rigid_motion_;  // Pi_R, and move() with the rigid part exact
  Vertex_matrix smoothed_radii_;  // S^-1 M (X - c)
  Eigen::PartialPivLU<Eigen::Matrix<double, 6, 6>> constraint_;
};

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
