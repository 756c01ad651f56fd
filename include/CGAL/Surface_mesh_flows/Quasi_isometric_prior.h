// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_QUASI_ISOMETRIC_PRIOR_H
#define CGAL_SURFACE_MESH_FLOWS_QUASI_ISOMETRIC_PRIOR_H

#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>
#include <CGAL/Surface_mesh_flows/Quasi_rigid_prior.h>
#include <CGAL/Surface_mesh_flows/internal/Lagged_edge_metric.h>
#include <CGAL/Surface_mesh_flows/internal/Quasi_isometric_solver.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Surface_mesh_flows {

/// How the stiffness of the isometric priors relates to the mesh.
enum class Isometric_scale {
  /// The text's form: lambda_iso w_ij [(v_i-v_j).d_ij]^2, a per-edge stiffness; the same value
  /// constrains a finer mesh less (the term of a smooth field shrinks with the squared edge
  /// length), so a 26K-vertex mesh is nearly free to stretch at lambda_iso = 50.
  per_edge,
  /// lambda_iso A w_ij [(v_i-v_j).d_ij / |d_ij|]^2 (A the surface area): the sum converges to
  /// lambda_iso A times a surface integral of the squared tangential strain, so the same
  /// lambda_iso constrains every level of a hierarchy alike (and stays scale invariant).
  relative_to_area
};

/// Settings of `Quasi_isometric_prior`.
struct Quasi_isometric_options {
  double stiffness = 0.1;  ///< lambda_iso (the text: 50 with `Isometric_scale::per_edge`)
  Isometric_scale scale = Isometric_scale::relative_to_area;
  /// lR: rigid motions (translations, rotations) move 1/lR times faster, as in the quasi-rigid
  /// prior; 1 gives the text's prior, in which they move as fast as in L2.
  double rigid_penalty = 1e-3;
  /// Cotangent weights below this fraction of the mean edge weight are raised to it.
  double minimum_weight_fraction = 0.1;
  /// Extra vertex pairs ("fake edges", e.g. across a limb) with the same term.
  std::vector<std::pair<int, int>> extra_edges;
  /// Weight of each extra edge, as a multiple of the mean cotangent weight.
  double extra_edge_weight = 1;
  /// Lagged factorization: ML is refactored when, after the best rigid fit, the edge vectors have
  /// moved by more than this fraction of their lengths (root mean square) since the last
  /// factorization; in between the factored ML is rotated with the shape (exact under rigid
  /// motions). 0: refactor at every update.
  double refactor_tolerance = 0.05;
};

/// Quasi-isometric prior (SPEC 2.3, text 3.4.3.3): with d_ij = x_i - x_j,
///   <U,V>_iso = <U,V>_L2 + sum_edges c_ij [(u_i-u_j).d_ij] [(v_i-v_j).d_ij]
///   (ML_iso V)_i = M_ii v_i + sum_{j in N1(i)} c_ij [(v_i-v_j).d_ij] d_ij
/// c_ij = lambda_iso w_ij (`per_edge`, the text) or lambda_iso A w_ij / |d_ij|^2
/// (`relative_to_area`, the default). The edge term vanishes exactly on fields that keep every
/// edge length to first order (rigid motions, bending of a flat sheet) and grows with stretching.
/// On top, rigid motions are made cheap (`rigid_penalty` lR, the quasi-rigid prior's role):
///   velocity = (ML_iso)^-1 dE + (1/lR - 1) Pi_R M^-1 dE
/// exact because ML_iso maps rigid fields u to M u (so it commutes with Pi_R).
///
/// Weights: w_ij = the cotangent weights (cot a_ij + cot b_ij)/2, raised to at least
/// `minimum_weight_fraction` times their mean (a negative weight would make the term indefinite,
/// a zero one let that edge stretch for free). Extra edges get `extra_edge_weight` times the mean.
/// Solve: ML_iso is a 3P x 3P sparse SPD matrix on interleaved coordinates (row 3i+c), factored
/// by `Solver` with its symbolic analysis done once per mesh and the numeric factorization lagged
/// (`refactor_tolerance`); between factorizations the factored matrix is rotated by the rigid fit
/// of the current state (`internal::Lagged_edge_metric`).
///
/// A model of `FlowPrior` with `apply()` (implicit steps run matrix-free CG) and `move()` (the
/// rigid part of an explicit step applied as an exact rigid motion). Cost per `update()`: O(E)
/// for the lag test, 6 products, and a numeric factorization when refactoring; each
/// `apply_inverse()` is one solve.
/// \tparam Solver an Eigen sparse SPD solver with `analyzePattern`/`factorize` (default
///         `internal::Sparse_cholesky`; `internal::Quasi_isometric_solver` is the PCG of the text)
template <class Solver = internal::Sparse_cholesky>
class Quasi_isometric_prior {
public:
  explicit Quasi_isometric_prior(Quasi_isometric_options options = {})
      : options_(std::move(options)),
        mover_(Quasi_rigid_penalties{rigid_penalty(options_), rigid_penalty(options_), 1.0}) {
    if (!(options_.stiffness >= 0) || !(options_.minimum_weight_fraction > 0) ||
        !(options_.extra_edge_weight > 0) || !(options_.rigid_penalty > 0 && options_.rigid_penalty <= 1) ||
        !(options_.refactor_tolerance >= 0))
      throw Invalid_input(
          "quasi-isometric prior: stiffness must be >= 0, weight fraction and extra edge weight > 0, "
          "rigid penalty in (0, 1], refactor tolerance >= 0");
  }

  void update(const Discrete_geometry& g) {
    const Vertex_matrix& X = g.positions();
    std::vector<std::pair<int, int>> edges = all_edges(g);
    if (metric_.number_of_vertices() != g.number_of_vertices() || metric_.edges() != edges)
      metric_.set_structure(g.number_of_vertices(), std::move(edges), g.number_of_vertices());
    if (metric_.needs_factorization(X, g.mass(), options_.refactor_tolerance))
      metric_.factor(X, edge_coefficients(g), g.mass());
    metric_.track(X, g.mass());
    rigid_.reset(X, g.mass(), options_.rigid_penalty, [&](const Vertex_matrix& v) { return metric_.multiply(v); });
    mover_.update(g);
  }

  /// out = G dE = (ML_iso)^-1 dE + (1/lR - 1) Pi_R M^-1 dE
  void apply_inverse(const Discrete_geometry&, const Vertex_matrix& dE, Vertex_matrix& out) const {
    out = metric_.solve(dE);
    rigid_.add_to_inverse(dE, out);
  }
  /// out = G^-1 v (uses the state of the last `update()`)
  void apply(const Discrete_geometry& g, const Vertex_matrix& v, Vertex_matrix& out) const {
    if (metric_.number_of_vertices() != g.number_of_vertices())
      throw std::logic_error("quasi-isometric prior: apply() before update()");
    out = metric_.multiply(v);
    rigid_.add_to_metric(v, out);
  }
  /// Explicit steps: the rigid part of v as an exact rigid motion (`Quasi_rigid_prior::move()`).
  void move(const Vertex_matrix& X, const Vertex_matrix& v, double dt, Vertex_matrix& out) const {
    mover_.move(X, v, dt, out);
  }

  /// ML_iso at g on interleaved coordinates (3P x 3P, symmetric positive-definite), without the
  /// rigid amplification.
  Sparse_matrix interleaved_metric_matrix(const Discrete_geometry& g) const {
    internal::Lagged_edge_metric<Solver> m;
    m.set_structure(g.number_of_vertices(), all_edges(g), g.number_of_vertices());
    m.factor(g.positions(), edge_coefficients(g), g.mass());
    return m.factored_matrix();
  }

  /// Numeric factorizations done so far (the lag's effect).
  int factorizations() const { return metric_.factorizations(); }
  const Quasi_isometric_options& options() const { return options_; }

private:
  static double rigid_penalty(const Quasi_isometric_options& o) {
    return o.rigid_penalty > 0 && o.rigid_penalty <= 1 ? o.rigid_penalty : 1.0;
  }

  std::vector<std::pair<int, int>> all_edges(const Discrete_geometry& g) const {
    std::vector<std::pair<int, int>> edges = g.edges();
    const Eigen::Index P = g.number_of_vertices();
    for (const auto& [i, j] : options_.extra_edges) {
      if (i < 0 || j < 0 || i >= P || j >= P || i == j)
        throw Invalid_input("quasi-isometric prior: extra edge (" + std::to_string(i) + ", " +
                            std::to_string(j) + ") is not a pair of distinct mesh vertices");
      edges.emplace_back(i, j);
    }
    return edges;
  }

  // c_e for the mesh edges (clamped cotangent weights) then the extra edges.
  Vector edge_coefficients(const Discrete_geometry& g) const {
    const Vertex_matrix& X = g.positions();
    const Sparse_matrix& L = g.cotangent_laplacian();
    const auto& edges = g.edges();
    const std::size_t E = edges.size(), n = E + options_.extra_edges.size();
    Vector c(static_cast<Eigen::Index>(n));
    double mean = 0;
    for (std::size_t e = 0; e < E; ++e)
      mean += (c(Eigen::Index(e)) = L.coeff(edges[e].first, edges[e].second)) / double(E);
    if (!(mean > 0)) throw Invalid_input("quasi-isometric prior: the mean cotangent weight is not positive");
    for (std::size_t e = 0; e < E; ++e)
      c(Eigen::Index(e)) = std::max(c(Eigen::Index(e)), options_.minimum_weight_fraction * mean);
    for (std::size_t k = 0; k < options_.extra_edges.size(); ++k) c(Eigen::Index(E + k)) = options_.extra_edge_weight * mean;
    c *= options_.stiffness;
    if (options_.scale == Isometric_scale::relative_to_area) {
      const double A = g.area();
      for (std::size_t e = 0; e < n; ++e) {
        const auto [i, j] = e < E ? edges[e] : options_.extra_edges[e - E];
        c(Eigen::Index(e)) *= A / (X.row(i) - X.row(j)).squaredNorm();
      }
    }
    return c;
  }

  Quasi_isometric_options options_;
  internal::Lagged_edge_metric<Solver> metric_;
  internal::Rigid_amplification rigid_;
  Quasi_rigid_prior mover_;
};

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
