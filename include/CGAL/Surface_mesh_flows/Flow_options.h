// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_FLOW_OPTIONS_H
#define CGAL_SURFACE_MESH_FLOWS_FLOW_OPTIONS_H

#include <vector>

namespace CGAL {
namespace Surface_mesh_flows {

/// Package-specific settings of the integrators. The standard ones come as CGAL named
/// parameters: `number_of_iterations` (default 1000), `visitor` (default none),
/// `do_self_intersection_tests` (default false), `sparse_linear_solver`.
/// How an explicit step answers a contact (faces that would meet): `slide` removes the normal
/// motion of the contact's vertices (along their vertex normals), and holds still those still
/// meeting; `hold` holds them still at once; `shorten_step` shortens the whole step.
enum class Contact_response { slide, hold, shorten_step };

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
  /// Explicit steps with `do_self_intersection_tests`: what a trial refused only because faces
  /// would meet is retried with (up to 8 times a step, at the same length) before the step of
  /// the whole surface is shortened.
  Contact_response contact_response = Contact_response::slide;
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
