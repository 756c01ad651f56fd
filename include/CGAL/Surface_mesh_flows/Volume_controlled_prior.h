// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_VOLUME_CONTROLLED_PRIOR_H
#define CGAL_SURFACE_MESH_FLOWS_VOLUME_CONTROLLED_PRIOR_H

#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>

#include <vector>

namespace CGAL {
namespace Surface_mesh_flows {

/// Volume-controlled prior (SPEC 2.6, text 3.7.2). With n_i the unit normals, N+(i) = i and its
/// one-ring, and m_j = M_jj / sum_{k in N+(j)} M_kk (the local volume change v_j . M_jj n_j
/// averaged over the one-ring area),
///   (Pi_VP v)_i = v_i - n_i sum_{j in N+(i)} m_j n_j . v_j    (removes the local volume change)
///   L_VP^-1 = lambda Id + (1 - lambda) Pi_VP
/// so the velocity is L_VP^-1 M^-1 dE/dX. lambda = 1 is the L2 prior; lambda -> 0 makes the
/// flow locally volume preserving (the text uses 1e-6). Tangential fields pass unchanged.
/// Equivalently L_VP^-1 M^-1 = M^-1 - (1 - lambda) N K N^T with K_ij = [j in N+(i)] m_j / M_jj
/// (`normal_correction`), the form in which implicit steps are solved by default: P unknowns,
/// the normal components of the new gradient, around the factor of the plain step's M + dt A.
/// L_VP^-1 M^-1 is also given explicitly (`inverse_matrix`: sparse, non-symmetric, the sparsity
/// of L_d per 3x3 block), for a general sparse solver passed as `sparse_linear_solver`.
/// A model of `FlowPrior` with an inverse matrix. O(P) per application.
class Volume_controlled_prior {
public:
  explicit Volume_controlled_prior(double lambda = 1e-6) : lambda_(lambda) {
    if (!(lambda > 0 && lambda <= 1))
      throw Invalid_input("volume-controlled prior: lambda must be in (0, 1]");
  }

  void update(const Discrete_geometry& g) {
    const auto& rings = g.one_rings();
    const Vector& M = g.mass();
    averaging_.resize(g.number_of_vertices());
    for (Eigen::Index j = 0; j < g.number_of_vertices(); ++j) {
      double ring_area = M(j);
      for (int k : rings[j]) ring_area += M(k);
      averaging_(j) = M(j) / ring_area;
    }
  }

  /// Pi_VP v.
  Vertex_matrix volume_preserving_part(const Discrete_geometry& g, const Vertex_matrix& v) const {
    const Vertex_matrix& N = g.vertex_normals();
    const auto& rings = g.one_rings();
    Vector normal_rate(v.rows());  // m_j n_j . v_j
    for (Eigen::Index j = 0; j < v.rows(); ++j) normal_rate(j) = averaging_(j) * N.row(j).dot(v.row(j));
    Vertex_matrix out = v;
    for (Eigen::Index i = 0; i < v.rows(); ++i) {
      double s = normal_rate(i);
      for (int j : rings[i]) s += normal_rate(j);
      out.row(i) -= s * N.row(i);
    }
    return out;
  }

  void apply_inverse(const Discrete_geometry& g, const Vertex_matrix& dE, Vertex_matrix& out) const {
    const Vertex_matrix v = g.mass().cwiseInverse().asDiagonal() * dE;
    out = lambda_ * v + (1 - lambda_) * volume_preserving_part(g, v);
  }

  /// K of L_VP^-1 M^-1 = M^-1 - weight N K N^T, and weight = 1 - lambda.
  Normal_correction normal_correction(const Discrete_geometry& g) const {
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(static_cast<std::size_t>(g.number_of_vertices()) * 8);
    const auto& rings = g.one_rings();
    for (Eigen::Index i = 0; i < g.number_of_vertices(); ++i) {
      t.emplace_back(i, i, averaging_(i) / g.mass()(i));
      for (int j : rings[i]) t.emplace_back(i, j, averaging_(j) / g.mass()(j));
    }
    Normal_correction correction{1 - lambda_, Sparse_matrix(g.number_of_vertices(), g.number_of_vertices())};
    correction.averaging.setFromTriplets(t.begin(), t.end());
    return correction;
  }

  /// L_VP^-1 M^-1 as a 3P x 3P sparse matrix on interleaved coordinates (row 3i+c).
  Sparse_matrix inverse_matrix(const Discrete_geometry& g) const {
    const Vertex_matrix& N = g.vertex_normals();
    const Vector& M = g.mass();
    const auto& rings = g.one_rings();
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(static_cast<std::size_t>(g.number_of_vertices()) * 9 * 8);
    auto add_block = [&](Eigen::Index i, Eigen::Index j) {
      const double s = (lambda_ - 1) * averaging_(j) / M(j);
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) t.emplace_back(3 * i + a, 3 * j + b, s * N(i, a) * N(j, b));
    };
    for (Eigen::Index i = 0; i < g.number_of_vertices(); ++i) {
      for (int a = 0; a < 3; ++a) t.emplace_back(3 * i + a, 3 * i + a, 1.0 / M(i));
      add_block(i, i);
      for (int j : rings[i]) add_block(i, j);
    }
    Sparse_matrix G(3 * g.number_of_vertices(), 3 * g.number_of_vertices());
    G.setFromTriplets(t.begin(), t.end());
    return G;
  }

  double lambda() const { return lambda_; }

private:
  double lambda_;
  Vector averaging_;  // m_j
};

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
