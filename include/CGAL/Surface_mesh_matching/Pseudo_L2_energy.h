// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_MATCHING_PSEUDO_L2_ENERGY_H
#define CGAL_SURFACE_MESH_MATCHING_PSEUDO_L2_ENERGY_H

#include <CGAL/Surface_mesh_matching/internal/Soft_distance_energy.h>

namespace CGAL {
namespace Surface_mesh_matching {

/// The pseudo-L2 distance (SPEC 3.3, text 3.6.2), with f, g as for the pseudo-Hausdorff
/// distance. f_i^(-1/(2 alpha)) is a soft nearest distance from x_i to Y (plus about eps), so
///   d_L2 = (1/A_X) sum_i M^X_ii (f_i^(-1/(2alpha)) - eps) [+ (1/A_Y) sum_j M^Y_jj (g_j^(-1/(2alpha)) - eps)]
///   dd_L2/dx_i = M^X_ii/(A_X A_Y) [ f_i^(-1/(2alpha)-1) sum_j M^Y_jj d_ij^-(alpha+1) (x_i - y_j)
///                                 + sum_j M^Y_jj g_j^(-1/(2alpha)-1) d_ij^-(alpha+1) (x_i - y_j) ]
/// is a mean (not a maximal) distance; `Distance_sides` chooses the sums (the first alone:
/// a partial template, a scan, onto a complete target; the second alone: the reverse). This
/// library weights each sum by the masses and normalizes by the area, where the text sums
/// vertices with weight 1: the result is a mean distance independent of the sampling density.
/// A model of `FlowEnergy` with a linearization.
class Pseudo_L2_energy : public internal::Soft_distance_energy<Pseudo_L2_energy> {
public:
  explicit Pseudo_L2_energy(const Surface_mesh_flows::Discrete_geometry& target,
                            const Surface_mesh_flows::Discrete_geometry& template_reference,
                            const Distance_options& options = Distance_options(),
                            Distance_sides sides = Distance_sides::symmetric)
      : internal::Soft_distance_energy<Pseudo_L2_energy>(target, template_reference, options, sides) {}

  double normalized_value(const internal::Soft_correspondence& c) const {
    const double k = -1 / (2 * c.alpha());
    double v = 0;
    if (c.has_template_sums()) v += c.template_weights().dot((k * c.log_f()).array().exp().matrix()) - c.epsilon();
    if (c.has_target_sums()) v += c.target_weights().dot((k * c.log_g()).array().exp().matrix()) - c.epsilon();
    return v;
  }
  void coefficients(const internal::Soft_correspondence& c, internal::Vector& log_a,
                    internal::Vector& log_b) const {
    const double k = -1 / (2 * c.alpha()) - 1;
    if (c.has_template_sums()) log_a = (c.template_weights().array().log() + k * c.log_f().array()).matrix();
    if (c.has_target_sums()) log_b = (c.target_weights().array().log() + k * c.log_g().array()).matrix();
  }
};

}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
