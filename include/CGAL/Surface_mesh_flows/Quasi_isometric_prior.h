// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_QUASI_ISOMETRIC_PRIOR_H
#define CGAL_SURFACE_MESH_FLOWS_QUASI_ISOMETRIC_PRIOR_H

#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>
#include <CGAL/Surface_mesh_flows/internal/Quasi_isometric_solver.h>
#include <CGAL/Surface_mesh_flows/internal/Sparse_solver.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Surface_mesh_flows {

/// Settings of `Quasi_isometric_prior`.
struct Quasi_isometric_options {
  double stiffness = 50;  ///< lambda_iso (the text's value)
  /// Cotangent weights below this fraction of the mean edge weight are raised to it.
  double minimum_weight_fraction = 0.1;
  /// Extra vertex pairs ("fake edges", e.g. across a limb) with the same term.
  std::vector<std::pair<int, int>> extra_edges;
  /// Weight of each extra edge, as a multiple of the mean cotangent weight.
  double extra_edge_weight = 1;
};

/// Quasi-isometric prior (SPEC 2.3, text 3.4.3.3): with d_ij = x_i - x_j,
///   <U,V>_L = <U,V>_L2 + lambda_iso sum_edges w_ij [(u_i-u_j).d_ij] [(v_i-v_j).d_ij]
///   (ML V)_i = M_ii v_i + lambda_iso sum_{j in N1(i)} w_ij [(v_i-v_j).d_ij] d_ij
/// The edge term vanishes exactly on fields that keep every edge length to first order
/// ((v_i - v_j).d_ij = 0: infinitesimal rigid motions, bending of a flat sheet) and grows with
/// stretching. It couples the coordinates: ML is assembled as a 3P x 3P sparse SPD matrix on
/// interleaved coordinates (row 3i+c) and (ML)^-1 dE is solved with a CGAL sparse solver traits
/// for SPD systems: by default a sparse LDLT factored once per `update()`; the PCG of the text
/// is `internal::Quasi_isometric_solver`. The direct solver was measured faster for explicit
/// and, by far, for implicit steps (which solve once per CG iteration, as the preconditioner);
/// the numbers are in doc/Surface_mesh_flows/priors_for_matching.md.
///
/// Weights: w_ij = the cotangent weights (cot a_ij + cot b_ij)/2 of the package's Laplacian,
/// raised to at least `minimum_weight_fraction` times their mean. Negative cotangents (obtuse
/// opposite angles) would make the term indefinite, and a zero weight would let that edge
/// stretch for free; a positive floor keeps every edge resisting. Extra edges get
/// `extra_edge_weight` times the mean weight.
/// Scale: w_ij is dimensionless and d_ij d_ij^T scales like M, so ML(sX) = s^2 ML(X): lambda_iso
/// is dimensionless and velocities are scale invariant with no further normalization. It is a
/// per-edge stiffness: on a finer mesh the same lambda_iso constrains less (the edge term of a
/// smooth field shrinks with the squared edge length), so coarse levels are stiffer.
///
/// A model of `FlowPrior` with `apply()` (ML v by one sparse product; implicit steps run
/// matrix-free CG), no `metric_matrix()` (ML is not coordinatewise). `update()` assembles ML in
/// O(E) and factors it; each `apply_inverse()` is one solve.
/// \tparam SolverTraits a CGAL sparse solver traits for SPD systems (default SimplicialLDLT)
template <class SolverTraits = internal::Default_symmetric_solver>
class Quasi_isometric_prior {
public:
  explicit Quasi_isometric_prior(Quasi_isometric_options options = {},
                                 SolverTraits solver = SolverTraits())
      : options_(std::move(options)), factored_(std::move(solver)) {
    if (!(options_.stiffness >= 0) || !(options_.minimum_weight_fraction > 0) ||
        !(options_.extra_edge_weight > 0))
      throw Invalid_input(
          "quasi-isometric prior: stiffness must be >= 0, weight fraction and extra edge weight > 0");
  }

  void update(const Discrete_geometry& g) {
    metric_ = interleaved_metric_matrix(g);
    if (!factored_.factor(metric_))
      throw std::runtime_error("quasi-isometric prior: the factorization of ML failed");
  }

  /// out = (ML)^-1 dE
  void apply_inverse(const Discrete_geometry&, const Vertex_matrix& dE, Vertex_matrix& out) const {
    Vector x;
    if (!factored_.solve(Vector(flat(dE)), x))
      throw std::runtime_error("quasi-isometric prior: the solve of ML G = dE failed");
    out.resize(dE.rows(), 3);
    flat(out) = x;
  }
  /// out = ML v (uses the matrix assembled by the last `update()`)
  void apply(const Discrete_geometry& g, const Vertex_matrix& v, Vertex_matrix& out) const {
    if (metric_.rows() != 3 * g.number_of_vertices())
      throw std::logic_error("quasi-isometric prior: apply() before update()");
    out.resize(v.rows(), 3);
    flat(out) = metric_ * flat(v);
  }

  /// ML on interleaved coordinates (3P x 3P, symmetric positive-definite).
  Sparse_matrix interleaved_metric_matrix(const Discrete_geometry& g) const {
    const Vertex_matrix& X = g.positions();
    const Eigen::Index P = g.number_of_vertices();
    const Sparse_matrix& L = g.cotangent_laplacian();
    const auto& edges = g.edges();
    std::vector<double> w(edges.size());
    double mean = 0;
    for (std::size_t e = 0; e < edges.size(); ++e)
      mean += (w[e] = L.coeff(edges[e].first, edges[e].second)) / static_cast<double>(edges.size());
    if (!(mean > 0)) throw Invalid_input("quasi-isometric prior: the mean cotangent weight is not positive");
    for (double& x : w) x = std::max(x, options_.minimum_weight_fraction * mean);
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(3 * static_cast<std::size_t>(P) + 36 * (edges.size() + options_.extra_edges.size()));
    for (Eigen::Index i = 0; i < P; ++i)
      for (int c = 0; c < 3; ++c) t.emplace_back(3 * i + c, 3 * i + c, g.mass()(i));
    auto add_edge = [&](int i, int j, double weight) {
      const Eigen::Vector3d d = (X.row(i) - X.row(j)).transpose();
      const Eigen::Matrix3d B = options_.stiffness * weight * d * d.transpose();
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
          t.emplace_back(3 * i + a, 3 * i + b, B(a, b));
          t.emplace_back(3 * j + a, 3 * j + b, B(a, b));
          t.emplace_back(3 * i + a, 3 * j + b, -B(a, b));
          t.emplace_back(3 * j + a, 3 * i + b, -B(a, b));
        }
    };
    for (std::size_t e = 0; e < edges.size(); ++e) add_edge(edges[e].first, edges[e].second, w[e]);
    for (const auto& [i, j] : options_.extra_edges) {
      if (i < 0 || j < 0 || i >= P || j >= P || i == j)
        throw Invalid_input("quasi-isometric prior: extra edge (" + std::to_string(i) + ", " +
                            std::to_string(j) + ") is not a pair of distinct mesh vertices");
      add_edge(i, j, options_.extra_edge_weight * mean);
    }
    Sparse_matrix ML(3 * P, 3 * P);
    ML.setFromTriplets(t.begin(), t.end());
    return ML;
  }

  const Quasi_isometric_options& options() const { return options_; }

private:
  static Eigen::Map<Vector> flat(Vertex_matrix& v) { return {v.data(), v.size()}; }
  static Eigen::Map<const Vector> flat(const Vertex_matrix& v) { return {v.data(), v.size()}; }

  Quasi_isometric_options options_;
  Sparse_matrix metric_;
  mutable internal::Factored_matrix<SolverTraits> factored_;
};

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
