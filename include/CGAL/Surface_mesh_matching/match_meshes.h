// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_MATCHING_MATCH_MESHES_H
#define CGAL_SURFACE_MESH_MATCHING_MATCH_MESHES_H

#include <CGAL/Surface_mesh_flows/Energy_sum.h>
#include <CGAL/Surface_mesh_flows/Point_constraint_energy.h>
#include <CGAL/Surface_mesh_flows/explicit_euler_flow.h>
#include <CGAL/Surface_mesh_flows/implicit_euler_flow.h>
#include <CGAL/Surface_mesh_matching/Curve_constraint_energy.h>
#include <CGAL/Surface_mesh_matching/Mesh_hierarchy.h>
#include <CGAL/Surface_mesh_matching/Prior_on_levels.h>
#include <CGAL/Surface_mesh_matching/Prior_schedule.h>
#include <CGAL/Surface_mesh_matching/Pseudo_L2_energy.h>
#include <CGAL/Surface_mesh_matching/Pseudo_hausdorff_energy.h>
#include <CGAL/Surface_mesh_matching/internal/parallel_for.h>
#include <CGAL/Surface_mesh_matching/internal/smooth_out_new_intersections.h>
#include <CGAL/Surface_mesh_matching/spectral_start.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Polygon_mesh_processing/locate.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <vector>

namespace CGAL {
namespace Surface_mesh_matching {

namespace SMF = Surface_mesh_flows;

enum class Matching_distance {
  pseudo_hausdorff,    ///< symmetric soft Hausdorff distance (SPEC 3.1)
  pseudo_l2,           ///< symmetric soft mean distance (SPEC 3.3)
  pseudo_l2_one_sided,       ///< template to target only: a partial template onto a complete target
  pseudo_l2_partial_target,  ///< target to template only: a complete template onto a partial target
  /// template to target only: the soft maximum over the template of its distance to the target
  pseudo_hausdorff_one_sided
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

/// Where the flow starts on the coarsest level.
enum class Matching_initialization {
  plain,    ///< the template as given (or prealigned)
  spectral  ///< the template flowed onto the images of a spectral start (SPEC 8, `spectral_start()`)
};

namespace internal {
// Coarse levels of at least 500 vertices: on the armadillo pair a 260-vertex level misled the
// finer ones (correspondence error 1.0% against 0.34% with 2600 vertices at the coarsest).
inline Hierarchy_options coarse_to_fine_defaults() {
  Hierarchy_options h;
  h.minimum_coarse_vertices = 500;
  return h;
}
}  // namespace internal

/// Settings of `match_meshes()`; every field has a working default.
struct Matching_options {
  Matching_distance distance = Matching_distance::pseudo_hausdorff;
  std::vector<Matching_stage> stages{{2, 0.05}, {4, 0.01}, {4, 0.002}};
  /// Pairs summed over: all pairs while P * Q (of a level) is at most this, padded nearest
  /// neighbourhoods beyond. All pairs pull limbs that are still far from their target, but the
  /// all-pairs soft minimum averages over the whole target: on the man and camel pose pairs
  /// their 1000-2000-vertex coarse levels matched with all pairs ended 2-3 times farther from
  /// the ground truth than with nearest neighbourhoods, in 4 times the time.
  double all_pairs_limit = 2.5e5;
  double padding = 0.5;            ///< delta of the nearest neighbourhoods
  /// At most this many points in a nearest neighbourhood (`Distance_options::neighbourhood_limit`;
  /// 0: no limit). 16 by measurement: the default match ended where it did without a limit on
  /// the armadillo, man-strong, camel, hand and bear pairs (correspondence RMS within 0.08% of
  /// the diagonal, the same Hausdorff distances), while one explicit iteration on the 117K-vertex
  /// armadillo pair with two limbs 45 degrees off took 0.39 s instead of 0.87 s.
  int neighbourhood_limit = 16;
  double curvature_weight = 0;     ///< gamma of the curvature-enhanced distance (0 = off)
  double curvature_smoothing = 0;  ///< beta of its curvature smoothing (`Distance_options::curvature_smoothing`)
  /// The one-sided distances (`pseudo_l2_one_sided`, `pseudo_hausdorff_one_sided`) only: their
  /// flows take the template's sums from a grid precomputed around the target
  /// (`Distance_options::precomputed_grid`), one per level and stage (the field depends on the
  /// level's target and on alpha and eps); the reported distances are evaluated exactly.
  bool precomputed_grid = false;
  double grid_spacing = 0.5;  ///< of that grid, in mean edge lengths of the level's target
  /// Explicit steps per stage at most (on the coarsest level). On the armadillo, man (17K and
  /// 28K) and camel pose pairs, 100 ended closer to the ground truth than 300 coarse to fine
  /// (a long coarse flow settles on the coarse target's sampling) and as close in a single
  /// level, but a 25-degree rigid motion of a small ellipsoid (all pairs) needs the 300.
  int iterations_per_stage = 300;
  /// Explicit steps at most of the last stage on each finer level, which starts close to the
  /// answer: on the armadillo, armadillo-strong, man (17K and 28K) and camel pose pairs 100
  /// ended within 0.02% of the diagonal of where 50 did (correspondence RMS), in 25% more time.
  int refinement_iterations = 50;
  double relative_energy_tolerance = 1e-7;
  /// With a `Prior_schedule`: explicit, then implicit steps at most under its second prior on
  /// the input pair, after the levels (without a schedule they are not used).
  int final_iterations = 30;
  int final_implicit_iterations = 5;
  /// Implicit steps after the last stage on the coarsest level (the only one of a single-level
  /// match), with the distance linearized: fast convergence near the minimum, with a step of
  /// 10 times the last explicit one. Finer levels have none: on the armadillo, man and camel
  /// pose pairs they cost 25-50% of those levels' time and ended no closer to the ground truth.
  int implicit_iterations = 20;
  /// Weight of the landmark term, which is weight * mean_k |x_k - p_k|^2 / s (s the target
  /// diagonal), comparable to the distance for weight ~ 1.
  double landmark_weight = 1.0;
  std::vector<Landmark> landmarks;
  /// Curve constraints (`Curve_constraint_energy`, weights relative to the distance term): chains
  /// of template vertices that should lie on curves sampled in the target's coordinates. They act
  /// on every level: a coarse level's chain is the chain's vertices that the level keeps (a curve
  /// with none left is skipped there), and its eps widens with the level's spacing as the
  /// distance's does. Without them, a coarse level aligns the surfaces and leaves the curves to
  /// the finest level, where they can only pull their neighbourhood along.
  std::vector<Curve_constraint> curves;
  double curve_alpha = 2;        ///< alpha of the curve terms (>= 1)
  double curve_epsilon = 0.002;  ///< eps of the curve terms on the input level, relative to the target diagonal
  /// Translate and scale the template to the target's centroid and area before matching.
  bool prealign = false;
  /// Coarse to fine (SPEC 4, text 3.5.2): template and target are simplified into this many
  /// levels (the input included), the flow runs on the coarsest pair with every stage, and on
  /// each finer pair, from the refined template, with the last stage. 1 matches the inputs
  /// only; 0 chooses by size: levels are added while the template's coarsest keeps at least
  /// `hierarchy.minimum_coarse_vertices` (here 500) vertices (none for a small template).
  int levels = 0;
  /// How the hierarchies are built (`level_ratio`, `minimum_coarse_vertices`,
  /// `part_boundary_importance`); `coarse_levels`, `level_sizes` and `protected_vertices` are
  /// set here: the landmarks are kept on every level, and the target's levels have the sizes of
  /// the template's, scaled by the ratio of the vertex counts.
  Hierarchy_options hierarchy = internal::coarse_to_fine_defaults();
  /// The start of the coarsest level's flow. `spectral`: a functional-map correspondence S
  /// (`spectral_start()` with `spectral`; landmarks enter it) between simplified copies of
  /// template and target (`spectral_vertices`), carried to the coarsest level's vertices, then
  /// the flow of E = (1 / (A s)) sum_i M_ii |x_i - y_S(i)|^2 (s the target diagonal) under the
  /// level's own prior for `spectral_flow_iterations` explicit steps (the prior keeps the
  /// template's shape coherent where S is noisy), then the stages as from a plain start.
  Matching_initialization initialization = Matching_initialization::plain;
  Spectral_start_options spectral;
  /// Vertices of the smaller of the two meshes on which the spectral start runs (the other is
  /// simplified in proportion; meshes this small are used as they are). Its own pair, not a
  /// level of the hierarchies: the coarsest levels are too coarse for it (the camel's 980 and
  /// 810 vertices gave a pointwise map of 5.1% RMS of the diagonal, 2500 and 2000 gave 1.7%),
  /// and ZoomOut costs O(n_X n_Y k) per round (about 5 s at this size).
  int spectral_vertices = 2000;
  /// At most this many steps of the flow onto the start's images (it stops earlier when the
  /// energy settles). 1000: on a 2K armadillo bent 80-90 degrees the match after 100 of them
  /// ended at 3.0% RMS (quasi-rigid) and 3.2% (quasi-isometric), far from the start's own 1.1%
  /// (the flow onto the images had not arrived); after 400, 1.8%; after 1000, 1.1% and 0.91%.
  int spectral_flow_iterations = 1000;
  /// With the spectral start, `iterations_per_stage` of the coarsest level's stages, from both
  /// starts compared (so that neither wins the comparison by a longer flow). The spectral start
  /// begins near the answer, where a long coarse flow only settles on the coarse target's
  /// sampling: with automatic parts, 100 against 300 ended closer to the ground truth on the
  /// armadillo, man and armadillo-strong pose pairs (correspondence RMS 0.47, 0.38, 0.68% of the
  /// diagonal against 0.57, 0.46, 0.73%), as close on the camel, man-strong and hand pairs, and
  /// the bear's Hausdorff distance moved by 0.03%; 50 gained a little more on the pose pairs and
  /// lost on the bear (held-out landmark error 6.2% against 5.0%).
  int spectral_iterations_per_stage = 100;
  /// The spectral start's images of the template's vertices (one row each) when the caller has
  /// them already (`spectral_start_positions()`, e.g. to find the parts of the articulated prior
  /// with `motion_segmentation()`); empty: computed here.
  SMF::Vertex_matrix spectral_images;
  /// With `spectral`: also run the coarsest level's stages from the plain start and keep the
  /// one whose final distance (last stage's parameters) is lower (SPEC 8's check; reported in
  /// `Matching_result::initialization_used`). Doubles the coarsest level's time.
  bool compare_starts = true;
  /// Compute `Matching_result::initial_distance`, `final_distance` and `correspondence`. A
  /// caller that locates the result itself (the cortical matching) sets false and saves two
  /// full-resolution distance evaluations and the closest-point search (on a 164K-vertex pair,
  /// a core's work during the hierarchies and 2 s after the flow).
  bool evaluate_result = true;
};

/// What happened on one level of the coarse-to-fine matching, coarsest first.
struct Matching_level {
  Eigen::Index template_vertices = 0, target_vertices = 0;
  int iterations = 0;
  double seconds = 0;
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
  std::vector<SMF::Flow_result> stages;  ///< per level: one per stage (then the coarsest level's implicit refinement)
  std::vector<Matching_level> levels;    ///< coarsest first; the last one is the input pair
  Matching_level final_phase;            ///< a `Prior_schedule`'s second prior on the input pair (0 iterations without)
  int iterations = 0;                    ///< accepted steps over all stages and levels
  double initial_distance = 0;           ///< the distance with the last stage's parameters, before
  double final_distance = 0;             ///< ... and after the flow
  double preparation_seconds = 0;        ///< the hierarchies and the initial distance
  double correspondence_seconds = 0;     ///< the final distance and the closest target points
  std::vector<Surface_location> correspondence;  ///< closest target point per template vertex
  /// The start the kept coarsest-level flow came from (`plain` unless the spectral start ran
  /// and won, or was not compared).
  Matching_initialization initialization_used = Matching_initialization::plain;
  double spectral_seconds = 0;        ///< the spectral start: correspondence and the flow onto it
  /// Why the spectral start could not run (a mesh of several components, too few vertices, no
  /// convergence), the match then starting plain; empty when it ran or was not asked for.
  std::string spectral_start_failure;
  /// The coarsest level's final distances (last stage's parameters) from each start; NaN where
  /// that start did not run (a soft distance can be negative: it subtracts eps).
  double plain_start_distance = std::numeric_limits<double>::quiet_NaN();
  double spectral_start_distance = std::numeric_limits<double>::quiet_NaN();
  bool ok() const { return status != SMF::Flow_status::stalled && !failed(); }
  /// A flow diverged or a solve failed: the matching stops there.
  bool failed() const {
    return status == SMF::Flow_status::diverged || status == SMF::Flow_status::solver_failed;
  }
};

namespace internal {

// The distance settings of `stage` for a template of P and a target of Q vertices.
inline Distance_options distance_options(const Matching_options& options, Eigen::Index P, Eigen::Index Q,
                                         const Matching_stage& stage) {
  Distance_options d;
  d.neighbourhood = double(P) * double(Q) <= options.all_pairs_limit ? Neighbourhood::all_pairs : Neighbourhood::nearest;
  d.padding = options.padding;
  d.neighbourhood_limit = options.neighbourhood_limit;
  d.curvature_weight = options.curvature_weight;
  d.curvature_smoothing = options.curvature_smoothing;
  d.alpha = stage.alpha;
  d.epsilon = stage.epsilon;
  d.grid_spacing = options.grid_spacing;
  return d;
}

inline bool is_one_sided_onto_target(Matching_distance d) {
  return d == Matching_distance::pseudo_l2_one_sided || d == Matching_distance::pseudo_hausdorff_one_sided;
}

// How a distance is used: a flow's energy (on the precomputed grid if asked for) or a single
// evaluation (always exact: a grid would cost more than it saves).
enum class Distance_use { flow, evaluation };

// Calls `f(distance)` with the distance of `options` from a template level (masses frozen at
// `reference`) to `target`, with the parameters of `stage`: all pairs while the level is small,
// nearest neighbourhoods beyond.
template <class F>
auto with_distance(const Matching_options& options, const SMF::Discrete_geometry& target,
                   const SMF::Discrete_geometry& reference, const Matching_stage& stage, Distance_use use, F&& f) {
  Distance_options d = distance_options(options, reference.number_of_vertices(), target.number_of_vertices(), stage);
  d.precomputed_grid = options.precomputed_grid && use == Distance_use::flow;
  switch (options.distance) {
    case Matching_distance::pseudo_hausdorff: return f(Pseudo_hausdorff_energy(target, reference, d));
    case Matching_distance::pseudo_hausdorff_one_sided:
      return f(Pseudo_hausdorff_energy(target, reference, d, Distance_sides::template_to_target));
    case Matching_distance::pseudo_l2: return f(Pseudo_L2_energy(target, reference, d, Distance_sides::symmetric));
    case Matching_distance::pseudo_l2_one_sided:
      return f(Pseudo_L2_energy(target, reference, d, Distance_sides::template_to_target));
    case Matching_distance::pseudo_l2_partial_target: break;
  }
  return f(Pseudo_L2_energy(target, reference, d, Distance_sides::target_to_template));
}

// The landmarks and curves of one level, in that level's vertex numbering.
struct Level_constraints {
  std::vector<Landmark> landmarks;
  std::vector<Curve_constraint> curves;
  double curve_epsilon = 1;  ///< absolute

  // `options`' constraints on level k of `levels`; `spacing` widens the curves' eps.
  static Level_constraints on_level(const Matching_options& options, const Mesh_hierarchy& levels, std::size_t k,
                                    double target_diagonal, double spacing) {
    Level_constraints c;
    for (const Landmark& l : options.landmarks) c.landmarks.push_back({levels.index_in_level(k, l.vertex), l.target});
    for (const Curve_constraint& curve : options.curves) {
      Curve_constraint kept{{}, curve.target_points, curve.weight};
      for (int v : curve.template_vertices)
        if (const int i = levels.index_in_level(k, v); i >= 0) kept.template_vertices.push_back(i);
      if (!kept.template_vertices.empty()) c.curves.push_back(std::move(kept));
    }
    c.curve_epsilon = options.curve_epsilon * target_diagonal * std::max(1.0, spacing);
    return c;
  }
  // The sum of the curve and landmark terms (the landmarks weighted as `options.landmark_weight`
  // says), passed to `f`.
  template <class F>
  auto with_energy(const Matching_options& options, double target_diagonal, F&& f) const {
    std::vector<SMF::Point_constraint_energy::Constraint> points;
    for (const Landmark& l : landmarks)
      points.push_back({l.vertex, l.target, options.landmark_weight / (double(landmarks.size()) * target_diagonal)});
    const SMF::Point_constraint_energy landmark_energy(points);
    const Curve_constraint_energy curve_energy(curves, options.curve_alpha, curve_epsilon);
    return f(SMF::Energy_sum<Curve_constraint_energy, SMF::Point_constraint_energy>(curve_energy, landmark_energy));
  }
};

// Runs `stages` (at most `iterations` explicit steps each), then `implicit_iterations` implicit
// steps, on one level: the template state `g` (masses frozen at `reference`) onto `target`.
template <class Prior, class NamedParameters>
void run_stages(SMF::Discrete_geometry& g, const SMF::Discrete_geometry& reference,
                const SMF::Discrete_geometry& target, Prior& prior, const Matching_options& options,
                const std::vector<Matching_stage>& stages, int iterations, int implicit_iterations,
                const Level_constraints& constraints, const NamedParameters& np, Matching_result& result) {
  constraints.with_energy(options, target.bounding_box_diagonal(), [&](const auto& constraint_energy) {

    double last_explicit_step = 0;
    SMF::Flow_options flow;
    flow.relative_energy_tolerance = options.relative_energy_tolerance;
    for (std::size_t k = 0; k < stages.size() && !result.failed(); ++k) {
      with_distance(options, target, reference, stages[k], Distance_use::flow, [&](const auto& distance) {
        const SMF::Energy_sum<std::decay_t<decltype(distance)>, std::decay_t<decltype(constraint_energy)>> energy(
            distance, constraint_energy);
        SMF::Flow_result r = SMF::explicit_euler_flow(g, energy, prior, flow, np.number_of_iterations(iterations));
        if (r.iterations > 0) last_explicit_step = r.time / r.iterations;
        result.stages.push_back(r);
        result.iterations += r.iterations;
        result.status = r.status;
        if (k + 1 < stages.size() || implicit_iterations == 0 || !(last_explicit_step > 0) ||
            result.failed())
          return;
        SMF::Flow_options implicit = flow;
        implicit.time_step = 10 * last_explicit_step;
        SMF::Flow_result ri = SMF::implicit_euler_flow(
            g, energy, prior, implicit, np.number_of_iterations(implicit_iterations));
        result.stages.push_back(ri);
        result.iterations += ri.iterations;
        // A refinement that cannot go on (its linear solve fails, or no shortened step decreases
        // the energy) ends at its last accepted state; the explicit flow's outcome stands.
        if (ri.status != SMF::Flow_status::solver_failed && ri.status != SMF::Flow_status::stalled)
          result.status = ri.status;
      });
    }
  });
}

// The coarsest level from the spectral start's `images` of its vertices: the prior flow onto
// them, the stages; and, with `compare_starts`, the stages from the plain start too, keeping the
// lower final distance.
template <class Prior, class NamedParameters>
void run_from_spectral_start(SMF::Discrete_geometry& level, const SMF::Discrete_geometry& reference,
                             const SMF::Discrete_geometry& target, const SMF::Vertex_matrix& images, Prior& prior,
                             const Matching_options& options, const std::vector<Matching_stage>& stages,
                             const Level_constraints& constraints, const NamedParameters& np,
                             Matching_result& result) {
  const auto start = std::chrono::steady_clock::now();
  const double diagonal = target.bounding_box_diagonal();
  const SMF::Point_constraint_energy pull = SMF::Point_constraint_energy::all_vertices(
      images, reference.mass() / (reference.area() * diagonal));
  SMF::Discrete_geometry from_spectral = level;
  SMF::Flow_options flow;
  flow.relative_energy_tolerance = options.relative_energy_tolerance;
  const bool guarded =
      parameters::choose_parameter(parameters::get_parameter(np, internal_np::do_self_intersection_tests), false);
  const SMF::Flow_result r = SMF::explicit_euler_flow(
      from_spectral, pull, prior, flow,
      parameters::number_of_iterations(options.spectral_flow_iterations).do_self_intersection_tests(guarded));
  result.spectral_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (r.status == SMF::Flow_status::diverged || r.status == SMF::Flow_status::solver_failed) {
    result.status = r.status;
    return;
  }
  auto run = [&](SMF::Discrete_geometry& g, Matching_result& partial) {
    run_stages(g, reference, target, prior, options, stages, options.spectral_iterations_per_stage,
               options.implicit_iterations, constraints, np, partial);
    return with_distance(options, target, reference, stages.back(), Distance_use::evaluation,
                         [&](const auto& distance) { return distance.value(g); });
  };
  Matching_result spectral_part;
  result.spectral_start_distance = run(from_spectral, spectral_part);
  Matching_result* kept = &spectral_part;
  Matching_result plain_part;
  if (options.compare_starts) {
    result.plain_start_distance = run(level, plain_part);
    if (plain_part.failed() || (!spectral_part.failed() && result.spectral_start_distance <= result.plain_start_distance))
      kept = &spectral_part;
    else
      kept = &plain_part;
  }
  if (kept == &spectral_part) {
    level = from_spectral;
    result.initialization_used = Matching_initialization::spectral;
  }
  result.stages.insert(result.stages.end(), kept->stages.begin(), kept->stages.end());
  result.iterations += kept->iterations;
  result.status = kept->status;
}

// The levels of the template and of the target: the template's by `options.levels`, the
// target's of proportional sizes (to the template's planned sizes, so that both are built at
// once). Single-level matching gets one-level hierarchies. `also` runs beside them.
template <class Task>
std::pair<Mesh_hierarchy, Mesh_hierarchy> matching_hierarchies(
    const SMF::Discrete_geometry& tmpl, const SMF::Discrete_geometry& target, const Matching_options& options,
    const std::vector<int>& labels, const Task& also) {
  if (options.levels < 0) throw SMF::Invalid_input("match_meshes: the number of levels must be >= 0");
  Hierarchy_options h = options.hierarchy;
  h.level_sizes.clear();
  h.protected_vertices.clear();
  Hierarchy_options t = h;  // the target's: sizes below, nothing protected
  for (const Landmark& l : options.landmarks) h.protected_vertices.push_back(l.vertex);
  h.coarse_levels = std::max(0, options.levels - 1);  // 0: automatic
  if (options.levels == 1) h.minimum_coarse_vertices = std::numeric_limits<int>::max();  // none
  const double ratio = double(target.number_of_vertices()) / double(tmpl.number_of_vertices());
  std::vector<int> planned;
  try {
    planned = hierarchy_level_sizes(int(tmpl.number_of_vertices()), h);
  } catch (const SMF::Invalid_input& e) {
    throw SMF::Invalid_input(std::string("match_meshes: the template's levels: ") + e.what());
  }
  auto target_options = [&](const std::vector<int>& template_sizes) {
    Hierarchy_options o = t;
    for (int size : template_sizes) o.level_sizes.push_back(std::max(4, int(std::lround(ratio * double(size)))));
    if (o.level_sizes.empty()) o.minimum_coarse_vertices = std::numeric_limits<int>::max();
    return o;
  };
  auto build = [](const SMF::Discrete_geometry& g, const Hierarchy_options& o, const std::vector<int>& l,
                  const char* which) {
    try {
      return build_mesh_hierarchy(g.positions(), g.faces(), o, l);
    } catch (const SMF::Invalid_input& e) {
      throw SMF::Invalid_input(std::string("match_meshes: the ") + which + "'s levels: " + e.what());
    }
  };
  std::optional<Mesh_hierarchy> template_levels, target_levels;
  std::exception_ptr target_error;
  parallel_invoke([&] { template_levels.emplace(build(tmpl, h, labels, "template")); },
                  [&] {  // its failure counts only if the template reaches its planned levels
                    try {
                      target_levels.emplace(build(target, target_options(planned), {}, "target"));
                    } catch (...) {
                      target_error = std::current_exception();
                    }
                  },
                  also);
  // An automatic choice drops the template levels its rules cannot reach: the target follows.
  std::vector<int> reached;
  for (std::size_t k = 1; k < template_levels->number_of_levels(); ++k)
    reached.push_back(int(template_levels->number_of_vertices(k)));
  if (reached.size() < planned.size())
    target_levels.emplace(build(target, target_options(reached), {}, "target"));
  else if (target_error)
    std::rethrow_exception(target_error);
  return {std::move(*template_levels), std::move(*target_levels)};
}

inline void check_spectral_options(const Matching_options& options) {
  check_spectral_start_options(options.spectral);
  if (options.spectral_vertices < 4) throw SMF::Invalid_input("match_meshes: spectral_vertices must be at least 4");
}
}  // namespace internal

/// The spectral start of `match_meshes()` (`Matching_options::initialization`), alone: a
/// target vertex for every template vertex, as positions (n_X x 3). `spectral_start()` runs on
/// copies of template and target simplified to about `options.spectral_vertices` vertices on
/// the smaller side (with `options.spectral`; `options.landmarks` enter it, on their nearest
/// simplified target vertices), and each template vertex takes the image of the nearest vertex
/// (at rest) of the simplified template.
/// \throws Invalid_input as `spectral_start()` and `build_mesh_hierarchy()` do.
inline SMF::Vertex_matrix spectral_start_positions(const SMF::Discrete_geometry& tmpl,
                                                   const SMF::Discrete_geometry& target,
                                                   const Matching_options& options) {
  internal::check_spectral_options(options);
  const double fraction = std::min(1.0, double(options.spectral_vertices) /
                                            double(std::min(tmpl.number_of_vertices(), target.number_of_vertices())));
  auto simplified = [&](const SMF::Discrete_geometry& g, const std::vector<int>& kept, const char* which) {
    Hierarchy_options h;
    const int size = int(std::lround(fraction * double(g.number_of_vertices())));
    if (size < g.number_of_vertices()) h.level_sizes = {size};
    else h.minimum_coarse_vertices = std::numeric_limits<int>::max();  // the mesh itself
    h.protected_vertices = kept;
    try {
      return build_mesh_hierarchy(g.positions(), g.faces(), h);
    } catch (const SMF::Invalid_input& e) {
      throw SMF::Invalid_input(std::string("match_meshes: the spectral start's ") + which + ": " + e.what());
    }
  };
  std::vector<int> landmark_vertices;
  for (const Landmark& l : options.landmarks) landmark_vertices.push_back(l.vertex);
  std::optional<Mesh_hierarchy> template_pair, target_pair;
  internal::parallel_invoke([&] { template_pair.emplace(simplified(tmpl, landmark_vertices, "template")); },
                            [&] { target_pair.emplace(simplified(target, {}, "target")); });
  const std::size_t kx = template_pair->coarsest_level(), ky = target_pair->coarsest_level();
  const SMF::Discrete_geometry X(template_pair->positions(kx), template_pair->faces(kx));
  const SMF::Discrete_geometry Y(target_pair->positions(ky), target_pair->faces(ky));
  std::vector<std::pair<int, int>> pairs;  // landmarks on their nearest target vertices
  for (const Landmark& l : options.landmarks) {
    Eigen::Index nearest;
    (Y.positions().rowwise() - l.target).rowwise().squaredNorm().minCoeff(&nearest);
    pairs.emplace_back(template_pair->index_in_level(kx, l.vertex), int(nearest));
  }
  const Spectral_start s = spectral_start(X, Y, options.spectral, pairs);
  SMF::Vertex_matrix images(tmpl.number_of_vertices(), 3);
  internal::parallel_for(std::size_t(images.rows()), [&](std::size_t i) {
    Eigen::Index nearest = template_pair->index_in_level(kx, int(i));
    if (nearest < 0) (X.positions().rowwise() - tmpl.positions().row(Eigen::Index(i))).rowwise().squaredNorm().minCoeff(&nearest);
    images.row(Eigen::Index(i)) = Y.positions().row(s.target_vertex[std::size_t(nearest)]);
  });
  return images;
}

/// Deforms `template_mesh` onto `target` by the gradient flow of a soft distance in the inner
/// product of `prior` (text chapter 3, SPEC 3): for each continuation stage (alpha, eps) an
/// explicit flow with step control, then implicit steps with the distance linearized; coarse
/// to fine over simplified levels of both meshes (`Matching_options::levels`), the template
/// reconstructed one level finer by pyramid coordinates after each level (`Mesh_hierarchy`).
/// The template keeps its connectivity; the result holds, for each template vertex, its
/// closest point on the target (face and barycentric coordinates).
///
///   E(X) = d(X, Y) + w mean_k |x_{v_k} - p_k|^2 / s + sum_c w_c D_c(X_chain_c, curve_c)
///   (d: pseudo-Hausdorff or pseudo-L2; D_c: `Curve_constraint_energy`)
///
/// \tparam TriangleMesh a model of `FaceListGraph` (triangles); the template also of
///         `MutableFaceGraph` for the positions
/// \tparam Prior a model of `FlowPrior` (for the implicit refinement: with `metric_matrix`,
///         `inverse_matrix` or `apply`), carried to the coarse levels by `Prior_on_levels`;
///         or a `Prior_schedule` of two such priors (the second after the levels, on the input pair)
/// \param np1 for the template: `vertex_point_map`, `vertex_index_map`, `visitor` (called at
///        each accepted step of every stage and level; on a coarse level `Flow_step::positions`
///        has that level's rows), `do_self_intersection_tests` (false; true also smooths out
///        the intersections a refinement from a coarser level creates)
/// \param np2 for the target: `vertex_point_map`, `vertex_index_map`
/// \throws Surface_mesh_flows::Invalid_input on invalid meshes (see `extract_mesh_matrices()`),
///         landmarks or curves out of range, an empty stage list, or levels the simplification cannot
///         reach (see `build_mesh_hierarchy()`)
/// A flow that stalls (no shortened step decreases the energy) leaves the template at its last
/// accepted state, with status `stalled`; a failed flow (`diverged`, or `solver_failed` in an
/// explicit stage) leaves it untouched. An implicit refinement whose solve fails or stalls
/// ends there without failing the match.
/// Cost per explicit step: one distance evaluation (O(PQ) all pairs, O((P+Q) log) nearest),
/// one prior application, one distance evaluation per trial step.
template <class TriangleMesh, class Prior, class NamedParameters1 = parameters::Default_named_parameters,
          class NamedParameters2 = parameters::Default_named_parameters>
Matching_result match_meshes(TriangleMesh& template_mesh, const TriangleMesh& target, Prior& prior,
                             const Matching_options& options = Matching_options(),
                             const NamedParameters1& np1 = parameters::default_values(),
                             const NamedParameters2& np2 = parameters::default_values()) {
  if (options.stages.empty()) throw SMF::Invalid_input("match_meshes: no continuation stage");
  if (options.final_iterations < 0 || options.final_implicit_iterations < 0)
    throw SMF::Invalid_input("match_meshes: final_iterations and final_implicit_iterations must be >= 0");
  if (options.precomputed_grid && !internal::is_one_sided_onto_target(options.distance))
    throw SMF::Invalid_input("match_meshes: the precomputed grid serves the one-sided distances only "
                             "(pseudo_l2_one_sided, pseudo_hausdorff_one_sided)");
  if (!(options.grid_spacing > 0) || !std::isfinite(options.grid_spacing))
    throw SMF::Invalid_input("match_meshes: grid_spacing must be positive");
  SMF::Discrete_geometry g = SMF::Discrete_geometry::from_mesh(template_mesh, {}, np1);
  const SMF::Discrete_geometry target_geometry = SMF::Discrete_geometry::from_mesh(target, {}, np2);
  for (const Landmark& l : options.landmarks)
    if (l.vertex < 0 || l.vertex >= g.number_of_vertices() || !l.target.allFinite())
      throw SMF::Invalid_input("match_meshes: landmark on vertex " + std::to_string(l.vertex) +
                               " is out of range or not finite");
  const Curve_constraint_energy curve_check(options.curves, options.curve_alpha);  // throws on bad curves
  for (std::size_t k = 0; k < options.curves.size(); ++k)
    for (int v : options.curves[k].template_vertices)
      if (v >= g.number_of_vertices())
        throw SMF::Invalid_input("match_meshes: curve " + std::to_string(k) + ": template vertex " + std::to_string(v) +
                                 " is out of range (the template has " + std::to_string(g.number_of_vertices()) + " vertices)");
  if (options.prealign) {
    const double scale = std::sqrt(target_geometry.area() / g.area());
    g.set_positions((scale * (g.positions().rowwise() - g.centroid())).rowwise() + target_geometry.centroid());
  }
  auto distance_to_target = [&](const SMF::Discrete_geometry& state, const SMF::Discrete_geometry& reference) {
    return internal::with_distance(options, target_geometry, reference, options.stages.back(),
                                   internal::Distance_use::evaluation,
                                   [&](const auto& distance) { return distance.value(state); });
  };

  Matching_result result;
  const bool guarded =
      parameters::choose_parameter(parameters::get_parameter(np1, internal_np::do_self_intersection_tests), false);
  const auto preparation = std::chrono::steady_clock::now();
  auto seconds_since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  const SMF::Discrete_geometry rest = g;
  auto& levels_prior = internal::levels_prior(prior);
  using Levels_prior = std::remove_reference_t<decltype(levels_prior)>;
  const std::vector<int> labels = Prior_on_levels<Levels_prior>::labels(levels_prior);
  const auto [template_levels, target_levels] = internal::matching_hierarchies(
      g, target_geometry, options, labels, [&] {
        if (options.evaluate_result) result.initial_distance = distance_to_target(rest, rest);
      });
  result.preparation_seconds = seconds_since(preparation);
  const std::size_t coarsest = template_levels.coarsest_level();
  SMF::Vertex_matrix X = template_levels.positions(coarsest);
  SMF::Vertex_matrix spectral_images;
  if (options.initialization == Matching_initialization::spectral) {
    const auto spectral = std::chrono::steady_clock::now();
    internal::check_spectral_options(options);  // settings are refused; only meshes fall back
    if (options.spectral_images.rows() > 0 && options.spectral_images.rows() != rest.number_of_vertices())
      throw SMF::Invalid_input("match_meshes: " + std::to_string(options.spectral_images.rows()) +
                               " spectral images for " + std::to_string(rest.number_of_vertices()) + " template vertices");
    try {
      spectral_images = template_levels.restrict_to_level(
          coarsest, options.spectral_images.rows() > 0 ? options.spectral_images
                                                       : spectral_start_positions(rest, target_geometry, options));
    } catch (const SMF::Invalid_input& e) {  // a mesh the spectral start cannot take: the plain start
      result.spectral_start_failure = e.what();
    }
    result.spectral_seconds = seconds_since(spectral);
  }
  for (std::size_t k = coarsest + 1; k-- > 0;) {
    const auto start = std::chrono::steady_clock::now();
    const int iterations_before = result.iterations;
    const std::size_t kt = std::min(k, target_levels.coarsest_level());
    // the inputs themselves on level 0, the simplified meshes above
    std::optional<SMF::Discrete_geometry> coarse_reference, coarse_target;
    if (k > 0) coarse_reference.emplace(template_levels.positions(k), template_levels.faces(k));
    if (kt > 0) coarse_target.emplace(target_levels.positions(kt), target_levels.faces(kt));
    const SMF::Discrete_geometry& level_reference = k > 0 ? *coarse_reference : rest;
    const SMF::Discrete_geometry& level_target = kt > 0 ? *coarse_target : target_geometry;
    SMF::Discrete_geometry level(X, template_levels.faces(k));
    // The sharpest eps follows the sampling: a level with n vertices of the same area is
    // spaced sqrt(Q / n) times wider than the input target, and cannot resolve finer.
    std::vector<Matching_stage> stages =
        k == coarsest ? options.stages : std::vector<Matching_stage>{options.stages.back()};
    const double spacing = std::sqrt(double(target_geometry.number_of_vertices()) /
                                     double(level_target.number_of_vertices()));
    for (Matching_stage& stage : stages)
      stage.epsilon = std::max(stage.epsilon, spacing * options.stages.back().epsilon);
    const internal::Level_constraints constraints = internal::Level_constraints::on_level(
        options, template_levels, k, target_geometry.bounding_box_diagonal(), spacing);
    auto run = [&](auto& level_prior) {
      if (k == coarsest && spectral_images.rows() > 0) {
        internal::run_from_spectral_start(level, level_reference, level_target, spectral_images, level_prior,
                                          options, stages, constraints, np1, result);
        return;
      }
      internal::run_stages(level, level_reference, level_target, level_prior, options, stages,
                           k == coarsest ? options.iterations_per_stage : options.refinement_iterations,
                           k == coarsest ? options.implicit_iterations : 0, constraints, np1, result);
    };
    if (k == 0)
      run(levels_prior);
    else
      Prior_on_levels<Levels_prior>::on_level(levels_prior, template_levels, k, level_reference, run);
    result.levels.push_back({level.number_of_vertices(), level_target.number_of_vertices(),
                             result.iterations - iterations_before, seconds_since(start)});
    if (result.failed()) return result;
    if constexpr (internal::is_prior_schedule<Prior>::value) {
      if (k == 0 && (options.final_iterations > 0 || options.final_implicit_iterations > 0)) {
        const auto final_start = std::chrono::steady_clock::now();
        const int before = result.iterations;
        const SMF::Flow_status status = result.status;
        internal::run_stages(level, level_reference, level_target, prior.then, options, {stages.back()},
                             options.final_iterations, options.final_implicit_iterations, constraints, np1, result);
        result.final_phase = {level.number_of_vertices(), level_target.number_of_vertices(),
                              result.iterations - before, seconds_since(final_start)};
        if (result.failed()) return result;
        // a final phase that stalls ends at its last accepted state; the match's outcome stands
        if (result.status == SMF::Flow_status::stalled) result.status = status;
      }
    }
    X = k > 0 ? template_levels.refine(k, level.positions()) : level.positions();
    if (k > 0 && guarded) {  // the refinement is no flow step: its new intersections are smoothed out
      const SMF::Vertex_matrix& finer_rest = k > 1 ? template_levels.positions(k - 1) : rest.positions();
      internal::smooth_out_new_intersections(X, template_levels.faces(k - 1), finer_rest);
    }
  }
  const auto correspondence = std::chrono::steady_clock::now();
  g.set_positions(X);
  SMF::write_positions(g.positions(), template_mesh, np1);
  if (!options.evaluate_result) return result;
  result.final_distance = distance_to_target(g, rest);

  // Closest target points, through an AABB tree of the target as its vertex point map gives it
  // (the positions the flow matched against).
  using Target_point_map = typename GetVertexPointMap<TriangleMesh, NamedParameters2>::const_type;
  using Point = typename boost::property_traits<Target_point_map>::value_type;
  using Kernel = typename GetGeomTraits<TriangleMesh, NamedParameters2>::type;
  using Primitive = AABB_face_graph_triangle_primitive<TriangleMesh, Target_point_map>;
  using Tree = AABB_tree<AABB_traits<Kernel, Primitive>>;
  Tree tree;
  Polygon_mesh_processing::build_AABB_tree(target, tree, np2);
  auto fim = CGAL::get_initialized_face_index_map(target, np2);
  result.correspondence.resize(static_cast<std::size_t>(g.number_of_vertices()));
  for (Eigen::Index i = 0; i < g.number_of_vertices(); ++i) {
    const Point p(g.positions()(i, 0), g.positions()(i, 1), g.positions()(i, 2));
    const auto location = Polygon_mesh_processing::locate_with_AABB_tree(p, tree, target, np2);
    const Point q = Polygon_mesh_processing::construct_point(location, target, np2);
    result.correspondence[std::size_t(i)] = {
        std::size_t(get(fim, location.first)),
        {CGAL::to_double(location.second[0]), CGAL::to_double(location.second[1]), CGAL::to_double(location.second[2])},
        Eigen::RowVector3d(CGAL::to_double(q.x()), CGAL::to_double(q.y()), CGAL::to_double(q.z()))};
  }
  result.correspondence_seconds = seconds_since(correspondence);
  return result;
}

}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
