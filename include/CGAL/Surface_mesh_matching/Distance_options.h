// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_MATCHING_DISTANCE_OPTIONS_H
#define CGAL_SURFACE_MESH_MATCHING_DISTANCE_OPTIONS_H

#include <cstddef>

namespace CGAL {
namespace Surface_mesh_matching {

/// Which vertex pairs the soft distances sum over.
enum class Neighbourhood {
  all_pairs,  ///< every (i, j): exact, O(PQ) per evaluation; the reference form
  nearest     ///< j with |x_i - y_j| <= (1 + padding) min_k |x_i - y_k| (and symmetrically):
              ///< O((P + Q) log) per evaluation for coarsely aligned shapes (SPEC 3.1)
};

/// Which sums of a soft distance are taken (SPEC 3.1, 3.3; text 3.6.2).
enum class Distance_sides {
  symmetric,           ///< template to target and target to template
  template_to_target,  ///< the template's sums only (over f_i): a partial template (a scan) onto a complete target
  target_to_template   ///< the target's sums only (over g_j): a complete template onto a partial target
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
  /// Margin m >= 0 of the nearest form's candidate sets, in units of the target's vertex
  /// spacing sqrt(area / vertices): each neighbourhood is filtered from points gathered by a
  /// kd-tree search of radius (1 + delta) d_min + (2 + delta) m, searched again only after a
  /// move beyond m. It trades the searches (most of the cost of a step) for longer lists to
  /// filter, and never changes the neighbourhoods.
  double neighbourhood_margin = 0.5;
  /// At most this many points in a nearest neighbourhood: its nearest ones (0: no limit). A
  /// vertex at distance d from the other surface has about 4 d^2 / h^2 points within (1 + delta)
  /// d (h the spacing), so without a limit the cost of a step on a far limb grows with the
  /// square of the resolution. The dropped points are the farthest; near the surface (d below
  /// the spacing) a neighbourhood holds a few points and none is dropped, far from it the kept
  /// ones are the patch around the nearest point, which the dropped ones surround, so the pull
  /// keeps its direction. With a limit the candidates are the `limit` nearest points at the
  /// last search, which the margin keeps until a move beyond m.
  int neighbourhood_limit = 0;
  /// gamma >= 0 of the curvature-enhanced distance (SPEC 3.2):
  /// d_ij = |x_i - y_j|^2 [1 + gamma (K_G(x_i) - K_G(y_j))^2] + eps^2, with the Gaussian
  /// curvatures made dimensionless by the squared target diagonal. 0 disables it.
  double curvature_weight = 0;
  /// beta in [0, 1] smoothing the curvatures as ((1 - beta) Id + beta h^2 K) K_G, h^2 the mean
  /// vertex area (so that beta is dimensionless).
  double curvature_smoothing = 0;
  /// Template-to-target distances only (not with the curvature weight): the template's sums f_i
  /// and their gradients, which depend on the position x_i alone, are sampled once on a regular
  /// grid around the target and interpolated trilinearly (points outside it are evaluated
  /// exactly). A step then costs O(P) instead of O(PQ) (all pairs) or P neighbourhood searches
  /// (nearest); the grid costs its nodes' exact evaluation once, and memory (40 bytes a node).
  bool precomputed_grid = false;
  /// Spacing of the grid, relative to the target's mean edge length: the soft distance varies
  /// on the scale of the target's sampling (ridges between its vertices, where eps is smaller),
  /// and a level of the coarse-to-fine matcher gets a grid as coarse as its own target.
  double grid_spacing = 0.5;
  /// How far the grid reaches beyond the target's bounding box, in target diagonals.
  double grid_padding = 0.1;
  /// A grid with more nodes is refused (Invalid_input), before any memory is taken.
  std::size_t grid_max_nodes = std::size_t(1) << 23;
};

}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
