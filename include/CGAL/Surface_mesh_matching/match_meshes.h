// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_MATCHING_MATCH_MESHES_H
#define CGAL_SURFACE_MESH_MATCHING_MATCH_MESHES_H

#include <CGAL/Surface_mesh_flows/Energy_sum.h>
#include <CGAL/Surface_mesh_flows/Point_constraint_energy.h>
#include <CGAL/Surface_mesh_flows/explicit_euler_flow.h>
#include <CGAL/Surface_mesh_flows/implicit_euler_flow.h>
#include <CGAL/Surface_mesh_matching/Pseudo_L2_energy.h>
#include <CGAL/Surface_mesh_matching/Pseudo_hausdorff_energy.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Polygon_mesh_processing/locate.h>

#include <array>
#include <vector>

namespace CGAL {
namespace Surface_mesh_matching {

namespace SMF = Surface_mesh_flows;

enum class Matching_distance {
  pseudo_hausdorff,    ///< symmetric soft Hausdorff distance (SPEC 3.1)
  pseudo_l2,           ///< symmetric soft mean distance (SPEC 3.3)
  pseudo_l2_one_sided,       ///< template to target only: a partial template onto a complete target
  pseudo_l2_partial_target   ///< target to template only: a complete template onto a partial target
};

/// One stage of the continuation: the flow runs with these distance parameters, then the next
/// stage sharpens them (a small alpha and a large eps smooth the energy landscape).
struct Matching_stage {
  double alpha;
  double epsilon;  ///< relative to the target's bounding-box diagonal
};

/// A landmark: template vertex `vertex` should land on `target` (target coordinates).
struct Landmark {
  int vertex;
  Eigen::RowVector3d target;
};

/// Settings of `match_meshes()`; every field has a working default.
struct Matching_options {
  Matching_distance distance = Matching_distance::pseudo_hausdorff;
  std::vector<Matching_stage> stages{{2, 0.05}, {4, 0.01}, {4, 0.002}};
  /// Pairs summed over: all pairs while P * Q is at most this, padded nearest neighbourhoods
  /// beyond (the all-pairs form also pulls limbs that are still far from their target).
  double all_pairs_limit = 4e6;
  double padding = 0.5;            ///< delta of the nearest neighbourhoods
  double curvature_weight = 0;     ///< gamma of the curvature-enhanced distance (0 = off)
  int iterations_per_stage = 300;  ///< explicit steps per stage at most
  double relative_energy_tolerance = 1e-7;
  /// Implicit steps after the last stage, with the distance linearized: fast convergence near
  /// the minimum, with a step of 10 times the last explicit one.
  int implicit_iterations = 20;
  /// Weight of the landmark term, which is weight * mean_k |x_k - p_k|^2 / s (s the target
  /// diagonal), comparable to the distance for weight ~ 1.
  double landmark_weight = 1.0;
  std::vector<Landmark> landmarks;
  /// Translate and scale the template to the target's centroid and area before matching.
  bool prealign = false;
};

/// Where a template vertex lands on the target: a face, barycentric coordinates with respect
/// to source(halfedge(f)), target(halfedge(f)), target(next(halfedge(f))), and the point.
struct Surface_location {
  std::size_t face;
  std::array<double, 3> barycentric;
  Eigen::RowVector3d point;
};

struct Matching_result {
  SMF::Flow_status status = SMF::Flow_status::max_iterations;
  std::vector<SMF::Flow_result> stages;  ///< one per stage, then the implicit refinement
  int iterations = 0;                    ///< accepted steps over all stages
  double initial_distance = 0;           ///< the distance with the last stage's parameters, before
  double final_distance = 0;             ///< ... and after the flow
  std::vector<Surface_location> correspondence;  ///< closest target point per template vertex
  bool ok() const {
    return status != SMF::Flow_status::stalled && status != SMF::Flow_status::diverged &&
           status != SMF::Flow_status::solver_failed;
  }
};

namespace internal {

// Runs the continuation stages (explicit steps) and the implicit refinement for one distance
// type; `make_distance(options)` builds the distance of a stage.
template <class Make_distance, class Prior, class NamedParameters>
void run_stages(SMF::Discrete_geometry& g, const SMF::Discrete_geometry& target, Prior& prior,
                const Matching_options& options, const Make_distance& make_distance,
                const NamedParameters& np, Matching_result& result) {
  const double s = target.bounding_box_diagonal();
  std::vector<SMF::Point_constraint_energy::Constraint> constraints;
  for (const Landmark& l : options.landmarks)
    constraints.push_back({l.vertex, l.target, options.landmark_weight / (double(options.landmarks.size()) * s)});
  const SMF::Point_constraint_energy landmarks(constraints);

  result.initial_distance = make_distance(options.stages.back()).value(g);
  double last_explicit_step = 0;
  SMF::Flow_options flow;
  flow.relative_energy_tolerance = options.relative_energy_tolerance;
  for (std::size_t k = 0; k < options.stages.size(); ++k) {
    const auto distance = make_distance(options.stages[k]);
    const SMF::Energy_sum<std::decay_t<decltype(distance)>, SMF::Point_constraint_energy> energy(distance, landmarks);
    const bool last = k + 1 == options.stages.size();
    SMF::Flow_result r = SMF::explicit_euler_flow(
        g, energy, prior, flow, np.number_of_iterations(options.iterations_per_stage));
    if (r.iterations > 0) last_explicit_step = r.time / r.iterations;
    result.stages.push_back(r);
    result.iterations += r.iterations;
    result.status = r.status;
    if (r.status == SMF::Flow_status::diverged || r.status == SMF::Flow_status::solver_failed) return;
    if (last && options.implicit_iterations > 0 && last_explicit_step > 0) {
      SMF::Flow_options implicit = flow;
      implicit.time_step = 10 * last_explicit_step;
      SMF::Flow_result ri = SMF::implicit_euler_flow(
          g, energy, prior, implicit, np.number_of_iterations(options.implicit_iterations));
      result.stages.push_back(ri);
      result.iterations += ri.iterations;
      result.status = ri.status;
    }
    if (last) {
      distance.update(g);  // neighbourhoods of the final state
      result.final_distance = distance.value(g);
    }
  }
}

}  // namespace internal

/// Deforms `template_mesh` onto `target` by the gradient flow of a soft distance in the inner
/// product of `prior` (text chapter 3, SPEC 3): for each continuation stage (alpha, eps) an
/// explicit flow with step control, then implicit steps with the distance linearized. The
/// template keeps its connectivity; the result holds, for each template vertex, its closest
/// point on the target (face and barycentric coordinates).
///
///   E(X) = d(X, Y) + w mean_k |x_{v_k} - p_k|^2 / s       (d: pseudo-Hausdorff or pseudo-L2)
///
/// \tparam TriangleMesh a model of `FaceListGraph` (triangles); the template also of
///         `MutableFaceGraph` for the positions
/// \tparam Prior a model of `FlowPrior` (for the implicit refinement: with `metric_matrix`,
///         `inverse_matrix` or `apply`)
/// \param np1 for the template: `vertex_point_map`, `vertex_index_map`, `visitor` (called at
///        each accepted step of every stage), `do_self_intersection_tests` (false)
/// \param np2 for the target: `vertex_point_map`, `vertex_index_map`
/// \throws Surface_mesh_flows::Invalid_input on invalid meshes (see `extract_mesh_matrices()`),
///         landmarks out of range, or an empty stage list
/// On a failed flow (`diverged`, `solver_failed`) the template is left untouched.
/// Cost per explicit step: one distance evaluation (O(PQ) all pairs, O((P+Q) log) nearest),
/// one prior application, one distance evaluation per trial step.
template <class TriangleMesh, class Prior, class NamedParameters1 = parameters::Default_named_parameters,
          class NamedParameters2 = parameters::Default_named_parameters>
Matching_result match_meshes(TriangleMesh& template_mesh, const TriangleMesh& target, Prior& prior,
                             const Matching_options& options = Matching_options(),
                             const NamedParameters1& np1 = parameters::default_values(),
                             const NamedParameters2& np2 = parameters::default_values()) {
  if (options.stages.empty()) throw SMF::Invalid_input("match_meshes: no continuation stage");
  SMF::Discrete_geometry g = SMF::Discrete_geometry::from_mesh(template_mesh, {}, np1);
  const SMF::Discrete_geometry target_geometry = SMF::Discrete_geometry::from_mesh(target, {}, np2);
  for (const Landmark& l : options.landmarks)
    if (l.vertex < 0 || l.vertex >= g.number_of_vertices() || !l.target.allFinite())
      throw SMF::Invalid_input("match_meshes: landmark on vertex " + std::to_string(l.vertex) +
                               " is out of range or not finite");
  if (options.prealign) {
    const double scale = std::sqrt(target_geometry.area() / g.area());
    g.set_positions((scale * (g.positions().rowwise() - g.centroid())).rowwise() + target_geometry.centroid());
  }
  const SMF::Discrete_geometry reference = g;

  Distance_options base;
  base.neighbourhood = double(g.number_of_vertices()) * double(target_geometry.number_of_vertices()) <=
                               options.all_pairs_limit
                           ? Neighbourhood::all_pairs
                           : Neighbourhood::nearest;
  base.padding = options.padding;
  base.curvature_weight = options.curvature_weight;
  auto stage_options = [&](const Matching_stage& stage) {
    Distance_options d = base;
    d.alpha = stage.alpha;
    d.epsilon = stage.epsilon;
    return d;
  };
  Matching_result result;
  if (options.distance == Matching_distance::pseudo_hausdorff) {
    internal::run_stages(g, target_geometry, prior, options, [&](const Matching_stage& stage) {
      return Pseudo_hausdorff_energy(target_geometry, reference, stage_options(stage));
    }, np1, result);
  } else {
    const L2_sides sides = options.distance == Matching_distance::pseudo_l2           ? L2_sides::symmetric
                           : options.distance == Matching_distance::pseudo_l2_one_sided ? L2_sides::template_to_target
                                                                                        : L2_sides::target_to_template;
    internal::run_stages(g, target_geometry, prior, options, [&](const Matching_stage& stage) {
      return Pseudo_L2_energy(target_geometry, reference, stage_options(stage), sides);
    }, np1, result);
  }
  if (!result.ok()) return result;
  SMF::write_positions(g.positions(), template_mesh, np1);

  // Closest target points, through an AABB tree of the target.
  using Point = typename boost::property_traits<
      typename GetVertexPointMap<TriangleMesh, NamedParameters2>::const_type>::value_type;
  using Kernel = typename Kernel_traits<Point>::Kernel;
  using Primitive = AABB_face_graph_triangle_primitive<TriangleMesh>;
  using Tree = AABB_tree<AABB_traits<Kernel, Primitive>>;
  Tree tree;
  Polygon_mesh_processing::build_AABB_tree(target, tree);
  auto fim = CGAL::get_initialized_face_index_map(target, np2);
  result.correspondence.resize(static_cast<std::size_t>(g.number_of_vertices()));
  for (Eigen::Index i = 0; i < g.number_of_vertices(); ++i) {
    const Point p(g.positions()(i, 0), g.positions()(i, 1), g.positions()(i, 2));
    const auto location = Polygon_mesh_processing::locate_with_AABB_tree(p, tree, target);
    const Point q = Polygon_mesh_processing::construct_point(location, target);
    result.correspondence[std::size_t(i)] = {
        std::size_t(get(fim, location.first)),
        {CGAL::to_double(location.second[0]), CGAL::to_double(location.second[1]), CGAL::to_double(location.second[2])},
        Eigen::RowVector3d(CGAL::to_double(q.x()), CGAL::to_double(q.y()), CGAL::to_double(q.z()))};
  }
  return result;
}

}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
