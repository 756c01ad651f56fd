// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_FLOW_OPTIONS_H
#define CGAL_SURFACE_MESH_FLOWS_FLOW_OPTIONS_H

#include <vector>

namespace CGAL {
namespace Surface_mesh_flows {

/// Package-specific settings of the integrators. The standard ones come as CGAL named
/// parameters: `number_of_iterations` (default 1000), `visitor` (default none),
/// `do_self_intersection_tests` (default false), `sparse_linear_solver`.
struct Flow_options {
  /// Explicit: first trial step (later steps adapt). Implicit: nominal step, restored after
  /// any shortening. 0 = automatic: the step whose largest vertex displacement is
  /// `initial_displacement` times the bounding-box diagonal.
  double time_step = 0;
  double initial_displacement = 0.01;
  /// Stop when |E_k - E_k+1| <= tolerance * |E_k| (0 disables).
  double relative_energy_tolerance = 1e-10;
  /// Stop when ||grad_L E||_L = sqrt(dE . (ML)^-1 dE) <= tolerance (0 disables).
  double gradient_tolerance = 0;
  /// Explicit steps are accepted when E(X - dt G) <= E(X) - armijo * dt * ||grad_L E||_L^2.
  double armijo = 1e-4;
  double step_shrink = 0.5;   ///< factor applied to dt when a trial step is refused
  double step_growth = 2.0;   ///< factor applied to dt after an accepted explicit step
  int max_step_reductions = 50;  ///< refusals in a row before the flow reports `stalled`
  /// Explicit steps with `do_self_intersection_tests`: a trial refused only because faces
  /// would meet is retried at the same length with their vertices held still (up to 8 times
  /// a step), so that a contact does not shorten the step of the whole surface. Off by default:
  /// on the articulated hand of match_meshes' demo the held vertices bend rigid parts and the
  /// match ends farther from the answer (2.7% against 1.3% correspondence RMS).
  bool hold_contacts = false;
  /// Implicit steps: refuse (and shorten) a step that increases the energy.
  bool require_energy_decrease = true;
  /// Iterative solves of implicit steps (CG of matrix-free priors, GMRES of priors with a
  /// `normal_correction`): relative residual and budget of products.
  double cg_tolerance = 1e-12;
  int cg_max_iterations = 500;
  /// Implicit steps of priors with a sparse metric (`metric_matrix`): flags of the vertices held
  /// where they are (Dirichlet conditions: an open mesh's boundary, vertices on no face).
  /// Empty (default): none. Other priors and the explicit flow refuse a non-empty set.
  std::vector<bool> fixed_vertices;
};

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
