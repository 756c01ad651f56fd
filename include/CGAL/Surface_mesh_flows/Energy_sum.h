// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_ENERGY_SUM_H
#define CGAL_SURFACE_MESH_FLOWS_ENERGY_SUM_H

#include <CGAL/Surface_mesh_flows/internal/Flow_driver.h>

namespace CGAL {
namespace Surface_mesh_flows {

/// E = E1 + E2 for two models of `FlowEnergy` (e.g. a distance plus landmark constraints); it
/// has a linearization when both have one, and an `update()` when either has one. The parts are
/// held by reference.
template <class Energy1, class Energy2>
class Energy_sum {
public:
  Energy_sum(const Energy1& first, const Energy2& second) : first_(first), second_(second) {}

  double value(const Discrete_geometry& g) const { return first_.value(g) + second_.value(g); }
  void differential(const Discrete_geometry& g, Vertex_matrix& dE) const {
    Vertex_matrix d2;
    first_.differential(g, dE);
    second_.differential(g, d2);
    dE += d2;
  }
  template <class E1 = Energy1, class E2 = Energy2,
            std::enable_if_t<internal::has_linearization<E1>::value &&
                             internal::has_linearization<E2>::value, int> = 0>
  void linearization(const Discrete_geometry& g, Sparse_matrix& A, Vertex_matrix& B) const {
    Sparse_matrix A2;
    Vertex_matrix B2;
    first_.linearization(g, A, B);
    second_.linearization(g, A2, B2);
    A += A2;
    B += B2;
  }

  template <class E1 = Energy1, class E2 = Energy2,
            std::enable_if_t<internal::has_update<E1>::value || internal::has_update<E2>::value, int> = 0>
  void update(const Discrete_geometry& g) const {
    internal::update_energy(first_, g);
    internal::update_energy(second_, g);
  }

private:
  const Energy1& first_;
  const Energy2& second_;
};

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
