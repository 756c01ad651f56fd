// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_MATCHING_DISTANCE_OPTIONS_H
#define CGAL_SURFACE_MESH_MATCHING_DISTANCE_OPTIONS_H

namespace CGAL {
namespace Surface_mesh_matching {

/// Which vertex pairs the soft distances sum over.
enum class Neighbourhood {
  all_pairs,  ///< every (i, j): exact, O(PQ) per evaluation; the reference form
  nearest     ///< j with |x_i - y_j| <= (1 + padding) min_k |x_i - y_k| (and symmetrically):
              ///< O((P + Q) log) per evaluation for coarsely aligned shapes (SPEC 3.1)
};

/// Parameters shared by the pseudo-Hausdorff and pseudo-L2 energies (SPEC 3.1-3.3).
struct Distance_options {
  /// Sharpness alpha >= 1 of the soft minimum/maximum (the text uses 2..4); larger values
  /// approach the exact distances but make the energy landscape rougher.
  double alpha = 4;
  /// eps > 0 regularizing d_ij = |x_i - y_j|^2 + eps^2, relative to the target's bounding-box
  /// diagonal.
  double epsilon = 1e-3;
  Neighbourhood neighbourhood = Neighbourhood::all_pairs;
  /// delta in (0, 1] of the nearest neighbourhoods.
  double padding = 0.5;
  /// Fixed neighbourhoods (`update()` of the energies) are rebuilt only once some template
  /// vertex has moved farther than this times epsilon since they were built; the kd-tree
  /// searches are most of the cost of a step. 0 rebuilds at every update. Measured on the
  /// armadillo pose pair: 0.02 matched as well as 0 in 70% of the time; 0.1 and 0.5 were
  /// faster but ended 1.7 and 2.6 times farther from the ground truth.
  double neighbourhood_refresh = 0.02;
  /// gamma >= 0 of the curvature-enhanced distance (SPEC 3.2):
  /// d_ij = |x_i - y_j|^2 [1 + gamma (K_G(x_i) - K_G(y_j))^2] + eps^2, with the Gaussian
  /// curvatures made dimensionless by the squared target diagonal. 0 disables it.
  double curvature_weight = 0;
  /// beta in [0, 1] smoothing the curvatures as ((1 - beta) Id + beta h^2 K) K_G, h^2 the mean
  /// vertex area (so that beta is dimensionless).
  double curvature_smoothing = 0;
};

}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
