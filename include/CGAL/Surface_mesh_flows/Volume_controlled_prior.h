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
/// L_VP^-1 is given explicitly (sparse, non-symmetric, the sparsity of L_d per 3x3 block), so
/// implicit steps solve (Id + dt L_VP^-1 M^-1 A) X' = X - dt L_VP^-1 M^-1 B with a general
/// sparse solver. A model of `FlowPrior` with an inverse matrix. O(P) per application.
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
