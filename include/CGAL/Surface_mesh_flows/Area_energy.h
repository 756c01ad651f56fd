// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_AREA_ENERGY_H
#define CGAL_SURFACE_MESH_FLOWS_AREA_ENERGY_H

#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>

namespace CGAL {
namespace Surface_mesh_flows {

/// Surface area as a flow energy: E = sum_f area(f), dE/dX = -L_d X (the mean-curvature
/// normal times the mass), linearized with the cotangent weights frozen: dE/dX ~ A X + B with
/// A = -L_d (symmetric positive semi-definite), B = 0. Its L2 flow is mean-curvature flow; its
/// implicit flow is implicit fairing (Desbrun et al. 1999). A model of `FlowEnergy`.
class Area_energy {
public:
  double value(const Discrete_geometry& g) const { return g.area(); }
  void differential(const Discrete_geometry& g, Vertex_matrix& dE) const {
    dE = -(g.cotangent_laplacian() * g.positions());
  }
  void linearization(const Discrete_geometry& g, Sparse_matrix& A, Vertex_matrix& B) const {
    A = -g.cotangent_laplacian();
    B = Vertex_matrix::Zero(g.number_of_vertices(), 3);
  }
};

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
