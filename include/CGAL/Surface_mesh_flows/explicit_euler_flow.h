// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_EXPLICIT_EULER_FLOW_H
#define CGAL_SURFACE_MESH_FLOWS_EXPLICIT_EULER_FLOW_H

#include <CGAL/Surface_mesh_flows/internal/Flow_driver.h>
#include <CGAL/Surface_mesh_flows/vertex_normals.h>

#include <algorithm>
#include <vector>

namespace CGAL {
namespace Surface_mesh_flows {

/// Explicit Euler gradient flow of `energy` in the inner product of `prior` (SPEC 1, eq. 3.11):
///   X' = X - dt (ML)^-1 dE/dX(X)
/// with step control on the energy: a trial step is shortened (dt *= step_shrink) until
/// E(X') <= E(X) - armijo dt ||grad_L E||_L^2 (and, with `do_self_intersection_tests`, until it
/// creates no new self-intersection; a trial refused only for that is first retried at the same
/// length with the vertices of the faces that would meet constrained, as
/// `Flow_options::contact_response` says: sliding along their normals' planes, then held); a step
/// that does not decrease the energy is never taken.
/// After a step accepted at its first trial length dt grows by step_growth. A prior with
/// `move(X, v, dt, X')` replaces X - dt v (the quasi-rigid prior applies its rigid part as an
/// exact rigid motion). An energy with `update(g)` is updated at each accepted state (the
/// distances fix their nearest neighbourhoods there, so that the step search sees a smooth
/// function). The geometry ends at the last accepted state.
///
/// \tparam Energy a model of `FlowEnergy`;  \tparam Prior a model of `FlowPrior`
/// \param geometry the mesh state, updated in place
/// \param np `number_of_iterations` (1000), `visitor` (callable `bool(const Flow_step&)`,
///        false stops the flow), `do_self_intersection_tests` (false; costs one exact test of
///        the face pairs that can meet per trial step, linear in F)
/// Cost per iteration: one differential, one prior update and application, and one energy
/// evaluation per trial step.
template <class Energy, class Prior, class NamedParameters = parameters::Default_named_parameters>
Flow_result explicit_euler_flow(Discrete_geometry& geometry, const Energy& energy, Prior& prior,
                                const Flow_options& options = Flow_options(),
                                const NamedParameters& np = parameters::default_values()) {
  if (!options.fixed_vertices.empty())
    throw Invalid_input("explicit Euler flow: fixed_vertices is for implicit flows only");
  internal::Flow_driver<NamedParameters> driver(geometry, options, np);
  Flow_result& result = driver.result();
  Vertex_matrix X = geometry.positions(), dE, velocity, trial;
  std::vector<char> constraint(static_cast<std::size_t>(X.rows()), 0);  // 0 free, 1 slides, 2 held
  Vertex_matrix normals;  // at X, for sliding vertices
  const bool slide = options.contact_response == Contact_response::slide;
  const int max_contact_retries = options.contact_response == Contact_response::shorten_step ? 0 : 8;
  double E = energy.value(geometry);
  if (!driver.start(E)) return result;
  double dt = options.time_step;
  while (result.iterations < driver.max_iterations()) {
    prior.update(geometry);
    if (internal::update_energy(energy, geometry)) E = energy.value(geometry);
    energy.differential(geometry, dE);
    prior.apply_inverse(geometry, dE, velocity);
    const double slope = (dE.array() * velocity.array()).sum();  // ||grad_L E||_L^2
    result.final_gradient_norm = std::sqrt(std::max(slope, 0.0));
    if (!std::isfinite(slope)) {
      result.status = Flow_status::diverged;
      break;
    }
    if (slope < 0) {  // the prior is not positive on this differential: no descent direction
      result.status = Flow_status::stalled;
      break;
    }
    if (slope <= options.gradient_tolerance * options.gradient_tolerance) {
      result.status = Flow_status::converged_gradient;
      break;
    }
    if (dt <= 0) dt = driver.automatic_step(geometry, velocity);
    bool accepted = false, constrained = false;
    int reductions = 0, retries = 0;
    double trial_energy = E;
    std::fill(constraint.begin(), constraint.end(), 0);
    for (; reductions <= options.max_step_reductions && !accepted; ++reductions) {
      internal::move_along(prior, X, velocity, dt, trial);
      if (constrained)
        for (Eigen::Index i = 0; i < X.rows(); ++i) {
          const char c = constraint[std::size_t(i)];
          if (c == 2) {
            trial.row(i) = X.row(i);
          } else if (c == 1) {
            const Eigen::RowVector3d d = trial.row(i) - X.row(i);
            trial.row(i) -= d.dot(normals.row(i)) * normals.row(i);
          }
        }
      // the first-order decrease of the step; with constrained vertices, of what moves
      const double decrease = constrained ? (dE.array() * (X - trial).array()).sum() : dt * slope;
      geometry.set_positions(trial);
      trial_energy = energy.value(geometry);
      const bool decreases =
          std::isfinite(trial_energy) && trial_energy <= E - options.armijo * decrease && trial_energy < E;
      accepted = decreases && driver.guard_accepts(trial, geometry.faces());
      if (!accepted) {
        ++result.rejected_steps;
        // constrains only for a trial the guard alone refused
        if (decreases && retries < max_contact_retries &&
            driver.constrain_contact_vertices(constraint, geometry.faces(), slide)) {
          if (slide && !constrained) normals = vertex_normals(X, geometry.faces());
          constrained = true;  // the same length again, the faces about to meet constrained
          ++retries;
          --reductions;
        } else {
          dt *= options.step_shrink;
        }
      }
    }
    if (!accepted) {
      geometry.set_positions(X);
      result.status = Flow_status::stalled;
      break;
    }
    X.swap(trial);
    const double old_energy = E;
    E = trial_energy;
    const bool full_step = reductions == 1;
    // a constrained step says little of convergence: most of the change may be held back
    if (driver.accept(X, old_energy, E, dt, result.final_gradient_norm, full_step && !constrained)) break;
    if (full_step) dt *= options.step_growth;  // grow only when the last length was accepted
  }
  result.final_energy = E;
  return result;
}

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
