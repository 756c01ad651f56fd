// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_SOBOLEV_PRIOR_H
#define CGAL_SURFACE_MESH_FLOWS_SOBOLEV_PRIOR_H

#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>
#include <CGAL/Surface_mesh_flows/internal/Sparse_solver.h>

#include <stdexcept>

namespace CGAL {
namespace Surface_mesh_flows {

/// How the Sobolev weights are given.
enum class Sobolev_scale {
  relative_to_area,  ///< lambda_abs = lambda * A, mu_abs = mu * A^2: the same smoothing at any scale
  absolute           ///< lambda and mu used as they are (lambda has units of area)
};

/// Sobolev H1 prior, and its higher-order form (SPEC 2.4, text 3.7.1):
///   ML = M - lambda L_d                            (H1, mu = 0)
///   ML = M - lambda L_d + mu L_d M^-1 L_d          (higher order, mu > 0)
/// sparse symmetric positive-definite (L_d is negative semi-definite). Velocities are
/// (ML)^-1 dE/dX: smooth fields are cheap, so the flow of any energy moves smoothly.
/// A model of `FlowPrior` with a metric matrix; `update()` assembles ML once per step and factors
/// it (cost of one sparse Cholesky) unless `set_refactorization_tolerance()` lets it keep the
/// last factored ML; each application is two triangular solves per coordinate.
/// \tparam SolverTraits a CGAL sparse solver traits for SPD systems (default `internal::Sparse_cholesky`)
template <class SolverTraits = internal::Default_symmetric_solver>
class Sobolev_prior {
public:
  explicit Sobolev_prior(double lambda, double mu = 0,
                         Sobolev_scale scale = Sobolev_scale::relative_to_area,
                         SolverTraits solver = SolverTraits())
      : lambda_(lambda), mu_(mu), scale_(scale), factored_(std::move(solver)) {
    if (!(lambda >= 0) || !(mu >= 0)) throw Invalid_input("Sobolev prior: weights must be >= 0");
  }

  /// Keep the factored ML while ||ML(X) - ML_factored||_F <= tolerance ||ML_factored||_F (0, the
  /// default: factor at every update). A lagged ML is still symmetric positive-definite, so the
  /// flow still descends; it is the metric of a nearby state (the factorization is most of an
  /// explicit step's cost on large meshes). `apply()` uses the same, factored, ML.
  void set_refactorization_tolerance(double tolerance) {
    if (!(tolerance >= 0)) throw Invalid_input("Sobolev prior: the refactorization tolerance must be >= 0");
    tolerance_ = tolerance;
  }

  void update(const Discrete_geometry& g) {
    Sparse_matrix metric = metric_matrix(g);
    if (tolerance_ > 0 && factored_.factored() && metric.rows() == metric_.rows() &&
        metric.nonZeros() == metric_.nonZeros() &&
        (metric - metric_).norm() <= tolerance_ * metric_.norm())
      return;
    metric_ = std::move(metric);
    if (!factored_.factor(metric_))
      throw std::runtime_error("Sobolev prior: factorization of M - lambda L_d failed");
  }

  void apply_inverse(const Discrete_geometry&, const Vertex_matrix& dE, Vertex_matrix& out) const {
    if (!factored_.solve(dE, out)) throw std::runtime_error("Sobolev prior: solve failed");
  }
  void apply(const Discrete_geometry& g, const Vertex_matrix& v, Vertex_matrix& out) const {
    out = metric_.rows() == g.number_of_vertices() ? Vertex_matrix(metric_ * v)
                                                   : Vertex_matrix(metric_matrix(g) * v);
  }

  Sparse_matrix metric_matrix(const Discrete_geometry& g) const {
    const double A = g.area();
    const double l = scale_ == Sobolev_scale::relative_to_area ? lambda_ * A : lambda_;
    const double m = scale_ == Sobolev_scale::relative_to_area ? mu_ * A * A : mu_;
    const Sparse_matrix& L = g.cotangent_laplacian();
    Sparse_matrix ML = -l * L;
    for (Eigen::Index i = 0; i < ML.rows(); ++i) ML.coeffRef(i, i) += g.mass()(i);
    if (m > 0) {
      const Sparse_matrix MinvL = g.mass().cwiseInverse().asDiagonal() * L;
      ML += m * Sparse_matrix(L * MinvL);
    }
    ML.makeCompressed();
    return ML;
  }

private:
  double lambda_, mu_;
  Sobolev_scale scale_;
  double tolerance_ = 0;
  Sparse_matrix metric_;
  mutable internal::Factored_matrix<SolverTraits> factored_;
};

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
