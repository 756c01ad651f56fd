// SPDX-License-Identifier: LGPL-3.0-or-later
// The FlowEnergy interface common to the soft distances: each distance gives its normalized
// value and the log-coefficients of its differential; evaluation, differential and
// linearization are shared.
#ifndef CGAL_SURFACE_MESH_MATCHING_INTERNAL_SOFT_DISTANCE_ENERGY_H
#define CGAL_SURFACE_MESH_MATCHING_INTERNAL_SOFT_DISTANCE_ENERGY_H

#include <CGAL/Surface_mesh_matching/internal/Soft_correspondence.h>

#include <vector>

namespace CGAL {
namespace Surface_mesh_matching {
namespace internal {

/// Distance: a class with `double normalized_value(const Soft_correspondence&) const` (the
/// distance divided by the scale) and `void coefficients(const Soft_correspondence&, Vector&
/// log_a, Vector& log_b) const` (see Soft_correspondence::accumulate), both over the sides the
/// correspondence takes.
template <class Distance>
class Soft_distance_energy {
public:
  Soft_distance_energy(const Discrete_geometry& target, const Discrete_geometry& template_reference,
                       const Distance_options& options, Distance_sides sides)
      : kernel_(target, template_reference, options, sides) {}

  /// Re-freezes the template masses (and curvatures) at `reference` (see the energy classes).
  void set_template_reference(const Discrete_geometry& reference) {
    kernel_.set_template_reference(reference);
  }

  /// Fixes the nearest neighbourhoods at `g` until the next update (the flows update at each
  /// accepted state): between updates the energy is a smooth function of the positions, so a
  /// step search is not defeated by neighbourhoods that change under it. Without updates they
  /// follow every evaluated state. No effect on the all-pairs form.
  void update(const Discrete_geometry& g) const { kernel_.fix_neighbourhoods(g); }

  double value(const Discrete_geometry& g) const {
    kernel_.evaluate(g);
    return kernel_.scale() * distance().normalized_value(kernel_);
  }
  void differential(const Discrete_geometry& g, Vertex_matrix& dE) const {
    kernel_.evaluate(g);
    Vector log_a, log_b;
    distance().coefficients(kernel_, log_a, log_b);
    kernel_.accumulate(log_a, log_b, dE);
  }
  /// dE/dx_i = sum_j w_ij (x_i - y_j) / s with the weights frozen: A = diag(sum_j w_ij / s)
  /// (positive), B_i = -sum_j w_ij y_j / s.
  void linearization(const Discrete_geometry& g, Surface_mesh_flows::Sparse_matrix& A,
                     Vertex_matrix& B) const {
    kernel_.evaluate(g);
    Vector log_a, log_b, weights;
    Vertex_matrix gradient;
    distance().coefficients(kernel_, log_a, log_b);
    kernel_.accumulate(log_a, log_b, gradient, &weights, &B);
    B = -B;
    A.resize(weights.size(), weights.size());
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(std::size_t(weights.size()));
    for (Eigen::Index i = 0; i < weights.size(); ++i) t.emplace_back(i, i, weights(i) / kernel_.scale());
    A.setFromTriplets(t.begin(), t.end());
  }

  const Soft_correspondence& correspondence() const { return kernel_; }

private:
  const Distance& distance() const { return static_cast<const Distance&>(*this); }
  mutable Soft_correspondence kernel_;  // caches the sums of the last evaluated state
};

}  // namespace internal
}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
