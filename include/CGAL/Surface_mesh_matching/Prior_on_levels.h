// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_MATCHING_PRIOR_ON_LEVELS_H
#define CGAL_SURFACE_MESH_MATCHING_PRIOR_ON_LEVELS_H

#include <CGAL/Surface_mesh_flows/Quasi_articulated_prior.h>
#include <CGAL/Surface_mesh_flows/Volumetric_isometric_prior.h>
#include <CGAL/Surface_mesh_matching/Mesh_hierarchy.h>

#include <vector>

namespace CGAL {
namespace Surface_mesh_matching {

/// Traits of how coarse-to-fine matching carries a prior to the levels of the template's
/// `Mesh_hierarchy`:
/// - `labels(prior)`: part labels per template vertex the hierarchy must respect (parts stay
///   connected and their boundaries survive longer); empty for none;
/// - `on_level(prior, hierarchy, k, rest_k, run)`: calls `run(p)` with the prior for level k,
///   whose rest geometry is `rest_k`.
/// The primary template fits the priors that compute everything from the geometry in
/// `update()` (L2, quasi-rigid, Sobolev, rigid + H1, quasi-isometric): the prior itself serves
/// every level. A prior with per-vertex data specializes it, as the quasi-articulated prior does.
template <class Prior>
struct Prior_on_levels {
  static std::vector<int> labels(const Prior&) { return {}; }
  template <class Run>
  static void on_level(Prior& prior, const Mesh_hierarchy&, std::size_t,
                       const Surface_mesh_flows::Discrete_geometry&, Run&& run) {
    run(prior);
  }
};

/// The segmentation is restricted to the level (same labels, same part tree, same options);
/// the hierarchy keeps each part connected, so the segmentation is valid there.
template <>
struct Prior_on_levels<Surface_mesh_flows::Quasi_articulated_prior> {
  using Prior = Surface_mesh_flows::Quasi_articulated_prior;
  static std::vector<int> labels(const Prior& prior) { return prior.segmentation().vertex_labels(); }
  template <class Run>
  static void on_level(const Prior& prior, const Mesh_hierarchy& hierarchy, std::size_t level,
                       const Surface_mesh_flows::Discrete_geometry& rest, Run&& run) {
    const Surface_mesh_flows::Part_segmentation& s = prior.segmentation();
    Prior on_level(Surface_mesh_flows::Part_segmentation(
                       rest, hierarchy.restrict_to_level(level, s.vertex_labels()), s.tree(), s.options()),
                   prior.penalties());
    run(on_level);
  }
};

/// A tetrahedralization per level: the level's surface vertices are the boundary of its own
/// tetrahedral mesh (same options). Embedding the finer surfaces in the coarsest tetrahedral
/// mesh instead would tie their vertices to coarse tetrahedra (a reduced, not a finer, model).
template <>
struct Prior_on_levels<Surface_mesh_flows::Volumetric_isometric_prior> {
  using Prior = Surface_mesh_flows::Volumetric_isometric_prior;
  static std::vector<int> labels(const Prior&) { return {}; }
  template <class Run>
  static void on_level(const Prior& prior, const Mesh_hierarchy&, std::size_t,
                       const Surface_mesh_flows::Discrete_geometry& rest, Run&& run) {
    Prior on_level(rest, prior.options());
    run(on_level);
  }
};

}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
