// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_CORTICAL_SURFACE_MATCHING_MATCH_CORTICAL_SURFACES_H
#define CGAL_CORTICAL_SURFACE_MATCHING_MATCH_CORTICAL_SURFACES_H

#include <CGAL/Cortical_surface_matching/Surface_map.h>
#include <CGAL/Cortical_surface_matching/partial_flattening.h>
#include <CGAL/Surface_mesh_flows/Rigid_sobolev_prior.h>
#include <CGAL/Surface_mesh_flows/Sobolev_prior.h>
#include <CGAL/Surface_mesh_flows/vertex_normals.h>
#include <CGAL/Surface_mesh_matching/match_meshes.h>

#include <chrono>
#include <vector>

namespace CGAL {
namespace Cortical_surface_matching {

/// A curve pair as the user gives it: a chain of template vertices and the subject curve as
/// points on (or near) the original subject surface T.
struct Curve_pair {
  std::vector<int> template_vertices;
  Surface_mesh_flows::Vertex_matrix subject_points;  ///< m x 3, on T
  /// Relative to the surface distance term. 0.1 by measurement (central sulcus constrained,
  /// four other sulci held out, curves on every level): fsaverage5 -> onavg DK Dice 0.880 and
  /// held-out distance 1.38 mm, -> HCP 0.896 and 1.35 mm; weight 1 gave 0.824 / 1.91 mm and
  /// 0.888 / 1.38 mm (the curve term outweighs the surface and drags the regions around it),
  /// 0.03 gave 0.884 / 1.42 mm and 0.898 / 1.36 mm.
  double weight = 0.1;
};

namespace internal {
// 100 explicit steps per stage, not match_meshes' 300: DK Dice fsaverage5 pial -> HCP
// midthickness 0.892 against 0.889 (unflattened) and 0.885 against 0.879 (one flattening step),
// in a third of the time; on the folded-sphere demo a mean vertex error of 0.002 against 0.36.
inline Surface_mesh_matching::Matching_options cortical_matching_defaults() {
  Surface_mesh_matching::Matching_options o;
  o.iterations_per_stage = 100;
  o.evaluate_result = false;  // the map is located on the flattened subject below
  return o;
}
}  // namespace internal

/// Settings of `match_cortical_surfaces()`; every field has a working default.
struct Cortical_matching_options {
  /// Flatten both surfaces before matching (step 1); false matches S and T themselves.
  bool flatten = true;
  Flattening_options flattening;
  /// The coarse-to-fine pseudo-Hausdorff match of S' onto T' (step 2): continuation stages,
  /// levels, landmarks (targets on T; carried to T' here), the curve terms' `curve_alpha` and
  /// `curve_epsilon` (the curves themselves are `match_cortical_surfaces()`' argument), etc.
  /// See `Matching_options`.
  /// Defaults of `Matching_options` except `iterations_per_stage` = 100 and `evaluate_result` =
  /// false (the distances and closest points of the match are not needed here). After the
  /// coarse-to-fine match, the flow continues on the full-resolution pair under the plain H1
  /// prior (the rigid component has vanished; text 4.3.2) with the curve constraints, the second
  /// prior of a `Surface_mesh_matching::Prior_schedule`: at most `matching.final_iterations`
  /// explicit steps (30), then `matching.final_implicit_iterations` implicit ones (5).
  Surface_mesh_matching::Matching_options matching = internal::cortical_matching_defaults();
  /// lR of the rigid + H1 prior (< 1 favours rigid motion) and lambda of its H1 part (relative
  /// to the template's area). 1e-4 and 5e-2 by measurement (doc/Cortical_surface_matching): with
  /// 1e-3 and 1e-2 the mean Dice of the subject's labels carried to the template was 0.881
  /// (fsaverage5 -> onavg) and 0.895 (-> HCP), now 0.888 and 0.901 (the other direction 0.885
  /// and 0.889, now 0.893 and 0.895), and the known-answer error at 5 mm fell from 0.88 to 0.85 mm.
  double rigid_penalty = 1e-4;
  double smoothness = 5e-2;
  /// lambda of the plain H1 prior of the refinement. A smaller one fits a brain of another
  /// shape more tightly and carries labels less well (1e-2: CIVET's Hausdorff distance 9.0 ->
  /// 5.3 mm, Dice 0.888 -> 0.883 on onavg).
  double refinement_smoothness = 5e-2;
  /// The priors keep their factored metric while it changes by at most this fraction
  /// (`Sobolev_prior::set_refactorization_tolerance()`; 0 factors it at every step).
  double refactorization_tolerance = 0.05;
};

/// What `match_cortical_surfaces()` returns.
struct Cortical_match {
  /// P_S x 3: each template vertex mapped onto the subject T (S's connectivity with these
  /// positions is the template mapped onto T).
  Surface_mesh_flows::Vertex_matrix mapped;
  /// Per template vertex, its point on T (face, corners, barycentric weights); the same point
  /// on T' located the deformed S' vertex. For field transfer (`transfer_labels()`).
  std::vector<Surface_point> on_subject;
  Surface_mesh_flows::Vertex_matrix flattened_template, flattened_subject;  ///< S', T'
  Surface_mesh_flows::Vertex_matrix deformed_template;  ///< S' after the flow (near T')
  /// The coarse-to-fine match and its H1 refinement (`matching.final_phase`)
  Surface_mesh_matching::Matching_result matching;
  Surface_mesh_flows::Flow_status status = Surface_mesh_flows::Flow_status::max_iterations;
  int iterations = 0;  ///< accepted flow steps, all stages
  double flattening_seconds = 0, matching_seconds = 0, mapping_seconds = 0;
  bool failed() const {
    return status == Surface_mesh_flows::Flow_status::diverged || status == Surface_mesh_flows::Flow_status::solver_failed;
  }
};

/// Cortical surface matching (SPEC 5, text chapter 4): template S (P vertices) onto subject T.
/// 1. S' = partially_flatten(S), T' = partially_flatten(T) (same connectivity as S, T);
/// 2. S' flows onto T' by the pseudo-Hausdorff distance under the rigid + H1 prior
///    (SPEC 2.5), coarse to fine (`Surface_mesh_matching::match_meshes()`), landmarks as point
///    constraints; then on the full-resolution pair under plain H1, with the curve constraints
///    E = d_H(S', T') + sum_k w_k D_k(chain_k, curve_k) + landmarks, explicit then implicit steps;
/// 3. each deformed S' vertex is located on T' (closest point on a face facing the vertex's normal,
///    `locate_points()`: face, barycentric weights) and evaluated at the same face and weights on
///    T: `mapped`.
/// Subject curves and landmark targets are given on T and carried to T' the same way.
/// \tparam TriangleMesh a model of `FaceListGraph` (closed triangle surfaces for volume control)
/// \param np1 for S: `vertex_point_map`, `vertex_index_map`, `visitor` (each accepted flow step of
///        every stage), `do_self_intersection_tests` (false; the guard of the flow on S')
/// \param np2 for T: `vertex_point_map`, `vertex_index_map`
/// \throws Surface_mesh_flows::Invalid_input on invalid meshes, curves or landmarks out of range
/// A failed flow (diverged, failed solve) returns with `failed()` true and `mapped` from the last
/// good state. Cost: dominated by the matching (see `match_meshes()`), O(P log) for the mapping.
template <class TriangleMesh, class NamedParameters1 = parameters::Default_named_parameters,
          class NamedParameters2 = parameters::Default_named_parameters>
Cortical_match match_cortical_surfaces(const TriangleMesh& template_surface, const TriangleMesh& subject,
                                       const std::vector<Curve_pair>& curves = {},
                                       const Cortical_matching_options& options = Cortical_matching_options(),
                                       const NamedParameters1& np1 = parameters::default_values(),
                                       const NamedParameters2& np2 = parameters::default_values()) {
  namespace SMF = Surface_mesh_flows;
  namespace SMM = Surface_mesh_matching;
  using Clock = std::chrono::steady_clock;
  auto seconds_since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  auto visitor = parameters::choose_parameter(parameters::get_parameter(np1, internal_np::visitor),
                                              [](const SMF::Flow_step&) { return true; });
  const bool guard = parameters::choose_parameter(
      parameters::get_parameter(np1, internal_np::do_self_intersection_tests), false);
  const auto np = parameters::visitor(visitor).do_self_intersection_tests(guard);

  SMF::Vertex_matrix VS, VT;
  SMF::Face_matrix FS, FT;
  SMF::extract_mesh_matrices(template_surface, VS, FS, {}, np1);
  SMF::extract_mesh_matrices(subject, VT, FT, {}, np2);
  for (std::size_t k = 0; k < curves.size(); ++k)
    for (int v : curves[k].template_vertices)
      if (v < 0 || v >= VS.rows())
        throw SMF::Invalid_input("curve " + std::to_string(k) + ": template vertex " + std::to_string(v) +
                                 " is out of range (the template has " + std::to_string(VS.rows()) + " vertices)");

  Cortical_match result;
  // 1. flattening
  auto start = Clock::now();
  internal::Mesh S = internal::mesh_from_matrices(VS, FS, "the template"), T = internal::mesh_from_matrices(VT, FT, "the subject");
  if (options.flatten) {
    SMF::Flow_result flattened[2];
    auto flatten = [&](internal::Mesh& mesh, const char* name, SMF::Flow_result& r) {
      try {
        r = partially_flatten(mesh, options.flattening);
      } catch (const SMF::Invalid_input& e) {
        throw SMF::Invalid_input(std::string("flattening ") + name + ": " + e.what());
      }
    };
    // concurrently: each flattening's solve is sequential
    Surface_mesh_matching::internal::parallel_invoke([&] { flatten(S, "the template", flattened[0]); },
                                                     [&] { flatten(T, "the subject", flattened[1]); });
    for (const SMF::Flow_result& r : flattened)
      if (!r.ok()) {
        result.status = r.status;
        return result;
      }
  }
  result.flattened_template = SMF::Discrete_geometry::from_mesh(S).positions();
  result.flattened_subject = SMF::Discrete_geometry::from_mesh(T).positions();
  result.flattening_seconds = seconds_since(start);

  // 2. matching S' -> T'; targets on T carried to T'
  start = Clock::now();
  const internal::Located_mesh subject_surface(VT, FT, "the subject");
  auto to_flattened = [&](const SMF::Vertex_matrix& points_on_T) {
    std::vector<Surface_point> located(std::size_t(points_on_T.rows()));
    for (Eigen::Index i = 0; i < points_on_T.rows(); ++i) {
      Surface_point& s = located[std::size_t(i)];
      subject_surface.locate(points_on_T.row(i), s.face, s.corners, s.weights);
    }
    return evaluate_points(located, result.flattened_subject);
  };
  SMM::Matching_options matching = options.matching;
  for (SMM::Landmark& l : matching.landmarks) {
    SMF::Vertex_matrix p(1, 3);
    p.row(0) = l.target;
    l.target = to_flattened(p).row(0);
  }
  // on every level of the match, and in the refinement
  for (const Curve_pair& c : curves) matching.curves.push_back({c.template_vertices, to_flattened(c.subject_points), c.weight});
  SMF::Rigid_sobolev_prior<> rigid_h1(options.rigid_penalty, options.smoothness);
  rigid_h1.set_refactorization_tolerance(options.refactorization_tolerance);
  SMF::Sobolev_prior<> h1(options.refinement_smoothness);
  h1.set_refactorization_tolerance(options.refactorization_tolerance);
  SMM::Prior_schedule schedule(rigid_h1, h1);
  result.matching = SMM::match_meshes(S, T, schedule, matching, np);
  result.iterations = result.matching.iterations;
  result.status = result.matching.status;
  const SMF::Discrete_geometry g = SMF::Discrete_geometry::from_mesh(S);
  result.deformed_template = g.positions();
  result.matching_seconds = seconds_since(start);

  // 3. S' -> T' -> T
  start = Clock::now();
  // on the face facing each vertex's normal: a vertex closest to the far wall of a fold of T'
  // would flip the triangles around it
  result.on_subject = locate_points(result.deformed_template, result.flattened_subject, FT,
                                    SMF::vertex_normals(result.deformed_template, FS));
  result.mapped = evaluate_points(result.on_subject, VT);
  result.mapping_seconds = seconds_since(start);
  return result;
}

}  // namespace Cortical_surface_matching
}  // namespace CGAL

#endif
