// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_IMPLICIT_FAIRING_H
#define CGAL_SURFACE_MESH_FLOWS_IMPLICIT_FAIRING_H

#include <CGAL/Surface_mesh_flows/Area_energy.h>
#include <CGAL/Surface_mesh_flows/L2_prior.h>
#include <CGAL/Surface_mesh_flows/Sobolev_prior.h>
#include <CGAL/Surface_mesh_flows/Volume_controlled_prior.h>
#include <CGAL/Surface_mesh_flows/implicit_euler_flow.h>

#include <algorithm>
#include <string>
#include <vector>

namespace CGAL {
namespace Surface_mesh_flows {

/// Settings of `implicit_fairing()`.
struct Fairing_options {
  /// Step dt relative to the surface area A of the input: dt_abs = time_step * A, so the same
  /// smoothing results at any scale and in any pose.
  double time_step = 1e-4;
  /// lambda of the volume-controlled prior (SPEC 2.6) in (0, 1]: 1 = plain implicit fairing,
  /// small values keep the local volume (the text uses 1e-6). Values < 1 need a closed mesh.
  double volume_control = 1;
  /// mu of the higher-order form relative to A^2 (0 = H1 fairing). Not combinable with volume
  /// control.
  double higher_order = 0;
  Mass_kind mass = Mass_kind::barycentric;
  /// Open meshes: the boundary vertices stay where they are (true, default: the fairing of a
  /// patch with its rim kept, as CGAL's `fair()`), or move with the flow (false: the natural
  /// boundary condition, under which the boundary curve shortens too). Vertices on no face
  /// never move.
  bool keep_boundary = true;
  /// Volume-controlled steps: the relative residual at which the iterative solve of the normal
  /// components (`Volume_controlled_prior::normal_correction`) stops. On CGAL's man (17K
  /// vertices, 10 steps) 1e-6 and 1e-10 put the surface within 9e-7 and 2e-10 of its size from
  /// a solve to rounding, in 0.45 and 0.85 times its time.
  double solver_tolerance = 1e-10;
};

/// Implicit fairing: the implicit flow of the surface area (SPEC 2.4 and 2.6), one of
///   H1 (Desbrun et al. 1999):      (M - dt L_d) X' = M X
///   higher order (mu > 0):          (M - dt L_d + mu L_d M^-1 L_d) X' = (M + mu L_d M^-1 L_d) X
///   volume-controlled (lambda < 1): (Id - dt L_VP^-1 M^-1 L_d) X' = X
/// for `number_of_iterations` steps (default 1). The cotangent weights, masses and normals are
/// those of the current step. On an open mesh the boundary is kept (`keep_boundary`): the
/// boundary rows become X'_i = X_i, so each step minimizes the area with the rim fixed. A step that would collapse a face or increase the area is
/// shortened; when no shortened step helps (status `stalled`: on CGAL's bull, camel and man a
/// thin feature collapses to needle triangles after a few steps of 1e-4) the mesh gets the last
/// accepted state, the smoothest one reached, and `iterations` says how many steps it took. On
/// failure (`diverged`, `solver_failed`) the mesh is left untouched.
///
/// \tparam TriangleMesh a model of `FaceListGraph` (triangles only)
/// \param np `number_of_iterations` (1), `vertex_point_map`, `vertex_index_map`, `visitor`,
///        `do_self_intersection_tests` (false), `sparse_linear_solver`
/// \throws Invalid_input on a mesh that is empty, not triangulated, has non-finite coordinates,
///         zero-area faces or non-manifold vertices, is open while volume control is asked, or
///         on options out of range
/// Cost per step: one sparse factorization of a P x P (H1, higher order) or 3P x 3P
/// (volume-controlled) system.
template <class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
Flow_result implicit_fairing(TriangleMesh& mesh, const Fairing_options& options = Fairing_options(),
                             const NamedParameters& np = parameters::default_values()) {
  if (!(options.time_step > 0) || !std::isfinite(options.time_step))
    throw Invalid_input("implicit fairing: time_step must be positive");
  if (!(options.volume_control > 0 && options.volume_control <= 1))
    throw Invalid_input("implicit fairing: volume_control must be in (0, 1]");
  if (!(options.solver_tolerance > 0 && options.solver_tolerance < 1))
    throw Invalid_input("implicit fairing: solver_tolerance must be in (0, 1)");
  if (!(options.higher_order >= 0) || !std::isfinite(options.higher_order))
    throw Invalid_input("implicit fairing: higher_order must be >= 0");
  const bool volume_controlled = options.volume_control < 1;
  if (volume_controlled && options.higher_order > 0)
    throw Invalid_input("implicit fairing: volume control and the higher-order form cannot be combined");

  Mesh_requirements requirements;
  requirements.closed = volume_controlled;
  Discrete_geometry geometry = Discrete_geometry::from_mesh(mesh, requirements, np, options.mass);
  const double area = geometry.area();

  Flow_options flow;
  flow.time_step = options.time_step * area;
  std::vector<bool> fixed(std::size_t(geometry.number_of_vertices()), true);
  for (Eigen::Index f = 0; f < geometry.faces().rows(); ++f)
    for (int c = 0; c < 3; ++c) fixed[std::size_t(geometry.faces()(f, c))] = false;
  if (volume_controlled)
    for (std::size_t v = 0; v < fixed.size(); ++v)
      if (fixed[v])
        throw Invalid_input("implicit fairing: vertex " + std::to_string(v) +
                            " is on no face; volume control needs every vertex on the surface");
  if (options.keep_boundary)
    for (std::size_t v = 0; v < fixed.size(); ++v) fixed[v] = fixed[v] || geometry.is_boundary_vertex()[v];
  if (std::find(fixed.begin(), fixed.end(), true) != fixed.end()) flow.fixed_vertices = std::move(fixed);
  flow.relative_energy_tolerance = 0;  // a fixed number of steps, as fairing is used
  flow.cg_tolerance = options.solver_tolerance;
  const int steps = parameters::choose_parameter(
      parameters::get_parameter(np, internal_np::number_of_iterations), 1);
  auto flow_np = np.number_of_iterations(steps);

  const Area_energy area_energy;
  Flow_result result;
  if (volume_controlled) {
    Volume_controlled_prior prior(options.volume_control);
    result = implicit_euler_flow(geometry, area_energy, prior, flow, flow_np);
  } else if (options.higher_order > 0) {
    Sobolev_prior<> prior(0, options.higher_order, Sobolev_scale::relative_to_area);
    result = implicit_euler_flow(geometry, area_energy, prior, flow, flow_np);
  } else {
    L2_prior prior;
    result = implicit_euler_flow(geometry, area_energy, prior, flow, flow_np);
  }
  if (result.ok() || result.status == Flow_status::stalled) write_positions(geometry.positions(), mesh, np);
  return result;
}

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
