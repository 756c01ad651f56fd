// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_L2_PRIOR_H
#define CGAL_SURFACE_MESH_FLOWS_L2_PRIOR_H

#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>

namespace CGAL {
namespace Surface_mesh_flows {

/// The L2 inner product <U,V> = U^T M V (L = Id): grad E = M^-1 dE/dX (SPEC 1).
/// A model of `FlowPrior` with a metric matrix (ML = M, diagonal). O(P) per application.
class L2_prior {
public:
  void update(const Discrete_geometry&) {}
  void apply_inverse(const Discrete_geometry& g, const Vertex_matrix& dE, Vertex_matrix& out) const {
    out = g.mass().cwiseInverse().asDiagonal() * dE;
  }
  void apply(const Discrete_geometry& g, const Vertex_matrix& v, Vertex_matrix& out) const {
    out = g.mass().asDiagonal() * v;
  }
  Sparse_matrix metric_matrix(const Discrete_geometry& g) const {
    Sparse_matrix M(g.number_of_vertices(), g.number_of_vertices());
    M.reserve(Eigen::VectorXi::Constant(g.number_of_vertices(), 1));
    for (Eigen::Index i = 0; i < g.number_of_vertices(); ++i) M.insert(i, i) = g.mass()(i);
    return M;
  }
};

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
