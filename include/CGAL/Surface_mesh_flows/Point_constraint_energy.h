// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_POINT_CONSTRAINT_ENERGY_H
#define CGAL_SURFACE_MESH_FLOWS_POINT_CONSTRAINT_ENERGY_H

#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>

#include <string>
#include <vector>

namespace CGAL {
namespace Surface_mesh_flows {

/// Point constraints: E = sum_k w_k |x_{v_k} - p_k|^2 for constrained vertices v_k with target
/// points p_k and weights w_k > 0 (landmarks; with every vertex constrained it pulls the mesh
/// onto a target shape). dE/dx_{v_k} = 2 w_k (x_{v_k} - p_k); exactly linear:
/// A = diag(2 w) on the constrained vertices, B = -2 w p. A model of `FlowEnergy`.
class Point_constraint_energy {
public:
  struct Constraint {
    int vertex;
    Eigen::RowVector3d target;
    double weight;
  };

  Point_constraint_energy() = default;
  explicit Point_constraint_energy(std::vector<Constraint> constraints)
      : constraints_(std::move(constraints)) {
    for (const Constraint& c : constraints_)
      if (!(c.weight > 0) || !c.target.allFinite() || c.vertex < 0)
        throw Invalid_input("point constraint on vertex " + std::to_string(c.vertex) +
                            ": needs a finite target and a positive weight");
  }

  /// Every vertex pulled to the matching row of `targets`, weighted by `weights`.
  static Point_constraint_energy all_vertices(const Vertex_matrix& targets, const Vector& weights) {
    std::vector<Constraint> c;
    c.reserve(static_cast<std::size_t>(targets.rows()));
    for (Eigen::Index i = 0; i < targets.rows(); ++i)
      c.push_back({static_cast<int>(i), targets.row(i), weights(i)});
    return Point_constraint_energy(std::move(c));
  }

  double value(const Discrete_geometry& g) const {
    check(g);
    double e = 0;
    for (const Constraint& c : constraints_)
      e += c.weight * (g.positions().row(c.vertex) - c.target).squaredNorm();
    return e;
  }
  void differential(const Discrete_geometry& g, Vertex_matrix& dE) const {
    check(g);
    dE = Vertex_matrix::Zero(g.number_of_vertices(), 3);
    for (const Constraint& c : constraints_)
      dE.row(c.vertex) += 2 * c.weight * (g.positions().row(c.vertex) - c.target);
  }
  void linearization(const Discrete_geometry& g, Sparse_matrix& A, Vertex_matrix& B) const {
    check(g);
    std::vector<Eigen::Triplet<double>> t;
    B = Vertex_matrix::Zero(g.number_of_vertices(), 3);
    for (const Constraint& c : constraints_) {
      t.emplace_back(c.vertex, c.vertex, 2 * c.weight);
      B.row(c.vertex) -= 2 * c.weight * c.target;
    }
    A.resize(g.number_of_vertices(), g.number_of_vertices());
    A.setFromTriplets(t.begin(), t.end());
  }

  const std::vector<Constraint>& constraints() const { return constraints_; }

private:
  void check(const Discrete_geometry& g) const {
    for (const Constraint& c : constraints_)
      if (c.vertex >= g.number_of_vertices())
        throw Invalid_input("point constraint on vertex " + std::to_string(c.vertex) +
                            ", but the mesh has " + std::to_string(g.number_of_vertices()) +
                            " vertices");
  }
  std::vector<Constraint> constraints_;
};

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
