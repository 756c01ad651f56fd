// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_CORTICAL_SURFACE_MATCHING_PARTIAL_FLATTENING_H
#define CGAL_CORTICAL_SURFACE_MATCHING_PARTIAL_FLATTENING_H

#include <CGAL/Surface_mesh_flows/implicit_fairing.h>

#include <string>

namespace CGAL {
namespace Cortical_surface_matching {

/// Settings of `partially_flatten()`.
struct Flattening_options {
  /// Implicit steps. A few large steps (text 4.3): the sulci fill in, the lobes stay. 1 by
  /// measurement: on fsaverage5 white against a warped copy the mean vertex error was 1.93 mm
  /// with 1 step, 3.17 mm with 3 (and 1.23 mm unflattened); DK Dice fsaverage5 pial -> HCP
  /// midthickness 0.885 with 1 step, 0.868 with 3.
  int steps = 1;
  /// dt of each step relative to the surface area A (dt_abs = time_step * A, the
  /// `Fairing_options` convention). Mean-curvature flow removes features of width up to about
  /// sqrt(4 steps dt_abs): one step of 1e-4 on a 90000 mm^2 hemisphere, about 6 mm.
  double time_step = 1e-4;
  /// lambda of the volume-controlled prior (SPEC 2.6): 1 = plain implicit fairing (the surface
  /// shrinks), small values (1e-6 in the text) keep the enclosed volume; needs a closed surface.
  /// 1e-6 by measurement: mean vertex error 1.56 mm against 1.93 mm plain (fsaverage5 white
  /// against a warped copy), DK Dice fsaverage5 pial -> HCP 0.893 against 0.885.
  double volume_control = 1e-6;
  /// Relative residual at which the iterative solve of a volume-controlled step stops
  /// (`Surface_mesh_flows::Fairing_options::solver_tolerance`).
  double solver_tolerance = 1e-8;
};

/// Partial flattening of a cortical surface by implicit mean-curvature fairing (SPEC 5 step 1,
/// text 4.3): `steps` implicit steps of
///   (M - dt L_d) X' = M X                      (volume_control = 1)
///   (Id - dt L_VP^-1 M^-1 L_d) X' = X          (volume_control < 1)
/// with M, L_d of the current step (`Surface_mesh_flows::implicit_fairing()`). Connectivity is
/// kept, so the flattened surface is vertex-for-vertex the input. Positions P x 3 in, P x 3 out.
/// \param np as `implicit_fairing()`
/// \throws Surface_mesh_flows::Invalid_input on invalid meshes or options (see `implicit_fairing()`)
/// \returns the flow's result; on failure the mesh is left untouched.
/// Cost: `steps` sparse factorizations of a P x P system, with volume control each followed by
/// a few dozen back-substitutions (GMRES on the normal components).
template <class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
Surface_mesh_flows::Flow_result partially_flatten(TriangleMesh& mesh, const Flattening_options& options = Flattening_options(),
                                                  const NamedParameters& np = parameters::default_values()) {
  if (options.steps < 1)
    throw Surface_mesh_flows::Invalid_input("partial flattening: steps must be >= 1, got " + std::to_string(options.steps));
  Surface_mesh_flows::Fairing_options fairing;
  fairing.time_step = options.time_step;
  fairing.volume_control = options.volume_control;
  fairing.solver_tolerance = options.solver_tolerance;
  return Surface_mesh_flows::implicit_fairing(mesh, fairing, np.number_of_iterations(options.steps));
}

/// The integral of the absolute mean curvature, sum_i M_ii |H_i| with |H_i| = |(M^-1 L_d X)_i| / 2:
/// the measure of folding that flattening reduces (mm for a surface in mm). Cost O(P).
inline double total_absolute_mean_curvature(const Surface_mesh_flows::Discrete_geometry& g) {
  return 0.5 * (g.mass().array() * g.mean_curvature_normal().rowwise().norm().array()).sum();
}

}  // namespace Cortical_surface_matching
}  // namespace CGAL

#endif
