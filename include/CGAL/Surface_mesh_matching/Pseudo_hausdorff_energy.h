// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_MATCHING_PSEUDO_HAUSDORFF_ENERGY_H
#define CGAL_SURFACE_MESH_MATCHING_PSEUDO_HAUSDORFF_ENERGY_H

#include <CGAL/Surface_mesh_matching/internal/Soft_distance_energy.h>

namespace CGAL {
namespace Surface_mesh_matching {

/// The pseudo-Hausdorff distance from the template X (the flow's mesh) to a fixed target Y as
/// a flow energy (SPEC 3.1, text eq. 3.19-3.20). With d_ij = |x_i - y_j|^2 + eps^2,
///   f_i = (1/A_Y) sum_j M^Y_jj d_ij^-alpha     g_j = (1/A_X) sum_i M^X_ii d_ij^-alpha
///   S   = (1/A_X) sum_i M^X_ii / f_i + (1/A_Y) sum_j M^Y_jj / g_j
///   d_H = S^(1/(2 alpha)) - eps
///   dd_H/dx_i = S^(1/(2alpha)-1) / (A_X A_Y) M^X_ii sum_j M^Y_jj (x_i - y_j) d_ij^-(alpha+1) (f_i^-2 + g_j^-2)
/// Symmetric in X and Y, mass weighted (so irregular sampling does not bias it), a soft maximum
/// of the nearest-point distances: it tends to the Hausdorff distance of the vertex sets as
/// alpha grows. One-sided (text 3.6.2, "derived in a similar fashion"; `Distance_sides`), S
/// keeps one of its sums and the differential the matching term:
///   template_to_target: S = (1/A_X) sum_i M^X_ii / f_i,
///     dd_H/dx_i = S^(1/(2alpha)-1) / (A_X A_Y) M^X_ii f_i^-2 sum_j M^Y_jj (x_i - y_j) d_ij^-(alpha+1)
///   (the soft maximum over the template of its distance to the target: a partial template onto
///   a complete target), and target_to_template with S = (1/A_Y) sum_j M^Y_jj / g_j and the
///   g_j^-2 term alone.
/// The template's masses M^X (and curvatures) are frozen at `template_reference`
/// (usually the template's initial state; `set_template_reference()` refreshes them), so the
/// value is an exact function of the positions and the differential is its gradient. With
/// `Neighbourhood::nearest` the sums run over padded nearest neighbourhoods (each normalized by
/// its own area). A model of `FlowEnergy` with a linearization.
/// Cost per evaluation: O(PQ) (all pairs) or O((P + Q) log(P + Q)) (nearest, aligned shapes);
/// a one-sided form evaluates only its sums.
class Pseudo_hausdorff_energy
    : public internal::Soft_distance_energy<Pseudo_hausdorff_energy> {
public:
  explicit Pseudo_hausdorff_energy(const Surface_mesh_flows::Discrete_geometry& target,
                                   const Surface_mesh_flows::Discrete_geometry& template_reference,
                                   const Distance_options& options = Distance_options(),
                                   Distance_sides sides = Distance_sides::symmetric)
      : internal::Soft_distance_energy<Pseudo_hausdorff_energy>(target, template_reference, options, sides) {}

  double normalized_value(const internal::Soft_correspondence& c) const {
    return std::exp(log_sum(c) / (2 * c.alpha())) - c.epsilon();
  }
  void coefficients(const internal::Soft_correspondence& c, internal::Vector& log_a,
                    internal::Vector& log_b) const {
    const double log_front = (1 / (2 * c.alpha()) - 1) * log_sum(c);
    if (c.has_template_sums())
      log_a = (log_front + c.template_weights().array().log() - 2 * c.log_f().array()).matrix();
    if (c.has_target_sums())
      log_b = (log_front + c.target_weights().array().log() - 2 * c.log_g().array()).matrix();
  }

private:
  // log S, summed in the log domain: 1/f_i ~ d^alpha underflows for large alpha.
  static double log_sum(const internal::Soft_correspondence& c) {
    internal::Log_sum sum;
    for (Eigen::Index i = 0; i < c.log_f().size(); ++i) sum.add(std::log(c.template_weights()(i)) - c.log_f()(i));
    for (Eigen::Index j = 0; j < c.log_g().size(); ++j) sum.add(std::log(c.target_weights()(j)) - c.log_g()(j));
    return sum.value();
  }
};

}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
