// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_MATCHING_PRIOR_SCHEDULE_H
#define CGAL_SURFACE_MESH_MATCHING_PRIOR_SCHEDULE_H

#include <type_traits>

namespace CGAL {
namespace Surface_mesh_matching {

/// Two priors one after the other, as `match_meshes()`' prior (text 4.3.2: rigid + H1 while
/// the surfaces are far apart, plain H1 once they are close). The match runs every level under
/// `first`; when the input level's flow under it ends (its relative energy change per step below
/// `Matching_options::relative_energy_tolerance`, or its step budget spent), the flow goes on
/// on the input pair under `then`: at most `Matching_options::final_iterations` explicit steps,
/// then `final_implicit_iterations` implicit ones, with the last stage's distance and every
/// landmark and curve. `then` serves the input level only, so it needs no `Prior_on_levels`.
/// Both priors are held by reference.
template <class First, class Then>
struct Prior_schedule {
  Prior_schedule(First& first_prior, Then& then_prior) : first(first_prior), then(then_prior) {}
  First& first;
  Then& then;
};

namespace internal {
template <class Prior>
struct is_prior_schedule : std::false_type {};
template <class First, class Then>
struct is_prior_schedule<Prior_schedule<First, Then>> : std::true_type {};

// The prior of the levels: a schedule's first, or the prior itself.
template <class Prior>
auto& levels_prior(Prior& prior) {
  if constexpr (is_prior_schedule<Prior>::value)
    return prior.first;
  else
    return prior;
}
}  // namespace internal

}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
