// SPDX-License-Identifier: LGPL-3.0-or-later
// The policies and the visitor that turn CGAL's edge collapse into the half-edge collapse
// simplification of the mesh hierarchy, with the history it needs (SPEC 4).
#ifndef CGAL_SURFACE_MESH_MATCHING_INTERNAL_HALF_EDGE_COLLAPSE_H
#define CGAL_SURFACE_MESH_MATCHING_INTERNAL_HALF_EDGE_COLLAPSE_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>
#include <CGAL/Surface_mesh_matching/pyramid_coordinates.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Edge_collapse_visitor_base.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/GarlandHeckbert_plane_policies.h>

#include <boost/optional.hpp>

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace CGAL {
namespace Surface_mesh_matching {
namespace internal {

using Simplification_kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Simplification_mesh = CGAL::Surface_mesh<Simplification_kernel::Point_3>;
using Simplification_vertex = Simplification_mesh::Vertex_index;

// Per input vertex: whether a collapse may remove it (protected and border vertices stay), the
// factor its removal cost is multiplied by (the importance of part-boundary vertices), and its
// part label (empty without a segmentation).
struct Vertex_rules {
  std::vector<char> removable;
  std::vector<double> importance;
  std::vector<int> labels;
  // A vertex goes only into a neighbour of its own part: its neighbours in that part then stay
  // connected through the kept vertex, so every part stays connected and keeps its neighbours.
  bool may_collapse(int removed, int kept) const {
    return removable[std::size_t(removed)] &&
           (labels.empty() || labels[std::size_t(removed)] == labels[std::size_t(kept)]);
  }
};

// What the policy and the visitor share about each mesh vertex.
// - The input vertex it stands for. The Euler collapse keeps the target of the edge's halfedge
//   and gives it the placement, the position of the input vertex that stays; so the kept mesh
//   vertex takes over that input vertex's identity.
// - A stamp of its 1-ring, renewed whenever a collapse changes the ring (the kept vertex and
//   its new neighbours), so the placement can reuse its ring tests: positions never change.
struct Vertex_state {
  std::vector<int> input_vertex;  // by Surface_mesh vertex index
  std::vector<unsigned> ring_stamp;
  unsigned last_stamp = 1;
  int operator()(Simplification_vertex v) const { return input_vertex[std::size_t(v)]; }
};

inline Eigen::RowVector3d to_row(const Simplification_kernel::Point_3& p) {
  return {p.x(), p.y(), p.z()};
}

// The 1-ring of v, counter-clockwise seen from outside (the sources of the halfedges around
// the target v come clockwise, so they are stored backwards).
inline void one_ring(Simplification_vertex v, const Simplification_mesh& mesh,
                     std::vector<Simplification_vertex>& ring) {
  ring.clear();
  for (auto h : halfedges_around_target(mesh.halfedge(v), mesh)) ring.push_back(mesh.source(h));
  std::reverse(ring.begin(), ring.end());
}

// Cost and placement of a half-edge collapse. The placement keeps one endpoint: the one of
// least cost
//   cost(remove r, keep k) = importance(r) * q_k^T (Q_r + Q_k) q_k
// (Q the Garland-Heckbert plane quadrics, CGAL's, summed over the collapses; q_k the
// homogeneous position of k) among the directions allowed: r removable into k (not protected,
// not on the border, k in the same part), and the projected ring of r star-shaped with respect
// to r (valid pyramid coordinates) and to k (the faces replacing the fan of r do not fold over
// in that plane; without this, the coarse levels fill up with folded rings that block further
// collapses). No placement, so no collapse, when neither direction is allowed. CGAL's link
// condition keeps the mesh manifold.
class Half_edge_collapse_policy {
  using Quadrics =
      Surface_mesh_simplification::GarlandHeckbert_plane_policies<Simplification_mesh,
                                                                  Simplification_kernel>;
  using Point = Simplification_kernel::Point_3;

public:
  // initialize() and update_after_collapse() maintain the quadrics.
  using Update_tag = CGAL::Tag_true;

  Half_edge_collapse_policy(Simplification_mesh& mesh, const Vertex_rules& rules,
                            const Vertex_state& state)
      : quadrics_(mesh),
        mesh_(mesh),
        rules_(rules),
        state_(state),
        checks_(mesh.number_of_halfedges()) {}

  template <class VertexPointMap>
  void initialize(const Simplification_mesh& mesh, VertexPointMap vpm,
                  const Simplification_kernel& traits) const {
    quadrics_.initialize(mesh, vpm, traits);
  }
  template <class Profile>
  void update_after_collapse(const Profile& profile, Simplification_vertex kept) const {
    quadrics_.update_after_collapse(profile, kept);
  }

  // Placement.
  template <class Profile>
  boost::optional<Point> operator()(const Profile& profile) const {
    const Eigen::Matrix4d Q = combined_quadric(profile);
    const double cost_keeping_v1 = cost(Q, profile.v0(), profile.p1());
    const double cost_keeping_v0 = cost(Q, profile.v1(), profile.p0());
    const bool v1_first = cost_keeping_v1 <= cost_keeping_v0;
    for (const bool keep_v1 : {v1_first, !v1_first}) {
      const auto removed_to_kept = keep_v1 ? profile.v0_v1() : profile.v1_v0();
      if (rules_.may_collapse(state_(mesh_.source(removed_to_kept)),
                              state_(mesh_.target(removed_to_kept))) &&
          is_valid_collapse(removed_to_kept))
        return keep_v1 ? profile.p1() : profile.p0();
    }
    return boost::none;
  }

  // Cost of the collapse to `placement`, the position of the endpoint kept.
  template <class Profile>
  boost::optional<double> operator()(const Profile& profile,
                                     const boost::optional<Point>& placement) const {
    if (!placement) return boost::none;
    const bool keeps_v0 = *placement == profile.p0();
    return cost(combined_quadric(profile), keeps_v0 ? profile.v1() : profile.v0(), *placement);
  }

  const Half_edge_collapse_policy& get_cost() const { return *this; }
  const Half_edge_collapse_policy& get_placement() const { return *this; }

private:
  template <class Profile>
  Eigen::Matrix4d combined_quadric(const Profile& profile) const {
    const auto vcm = quadrics_.vcm();
    return get(vcm, profile.v0()) + get(vcm, profile.v1());
  }
  double cost(const Eigen::Matrix4d& Q, Simplification_vertex removed, const Point& kept) const {
    const Eigen::Vector4d q(kept.x(), kept.y(), kept.z(), 1.0);
    return rules_.importance[std::size_t(state_(removed))] * q.dot(Q * q);
  }

  // The projected ring of the source r of `removed_to_kept` is star-shaped with respect to r
  // (valid pyramid coordinates) and to the target k (the faces replacing the fan of r do not
  // fold over in that plane). Reused while the ring of r keeps its stamp.
  bool is_valid_collapse(Simplification_mesh::Halfedge_index removed_to_kept) const {
    const Simplification_vertex removed = mesh_.source(removed_to_kept);
    Check& check = checks_[std::size_t(removed_to_kept)];
    const unsigned stamp = state_.ring_stamp[std::size_t(removed)];
    if (check.stamp == stamp) return check.valid;
    one_ring(removed, mesh_, ring_);
    ring_positions_.clear();
    for (auto u : ring_) ring_positions_.push_back(to_row(mesh_.point(u)));
    projection_.assign(ring_positions_);
    const auto kept = std::find(ring_.begin(), ring_.end(), mesh_.target(removed_to_kept));
    check.stamp = stamp;
    check.valid =
        projection_.is_star_shaped_around(projection_.project(to_row(mesh_.point(removed)))) &&
        projection_.is_star_shaped_around_vertex(std::size_t(kept - ring_.begin()));
    return check.valid;
  }

  // The last ring test of a halfedge and the stamp of its source's ring then (0: none yet).
  struct Check {
    unsigned stamp = 0;
    bool valid = false;
  };

  Quadrics quadrics_;
  const Simplification_mesh& mesh_;
  const Vertex_rules& rules_;
  const Vertex_state& state_;
  // Scratch space of is_valid_collapse(), kept to avoid allocations per evaluated edge.
  mutable std::vector<Simplification_vertex> ring_;
  mutable std::vector<Eigen::RowVector3d> ring_positions_;
  mutable Projected_ring projection_;
  mutable std::vector<Check> checks_;  // by Surface_mesh halfedge index
};

// What the simplification records: every removal in order, and for each level reached the
// number of removals before it and its faces (input indices).
struct Collapse_history {
  std::size_t vertex_count = 0;          // vertices of the current mesh
  std::vector<Removed_vertex> removals;  // input indices
  std::vector<std::size_t> level_ends;
  std::vector<Surface_mesh_flows::Face_matrix> level_faces;
};

// Records the collapse history: every removal with its pyramid coordinates, and a level
// whenever the vertex count reaches the next level size. CGAL copies the visitor, so the
// history lives outside it.
class History_visitor
    : public Surface_mesh_simplification::Edge_collapse_visitor_base<Simplification_mesh> {
  using Point = Simplification_kernel::Point_3;

public:
  History_visitor(const Simplification_mesh& mesh, Vertex_state& state,
                  const std::vector<int>& level_sizes, Collapse_history& history)
      : mesh_(mesh), state_(state), level_sizes_(level_sizes), history_(history) {}

  template <class Profile>
  void OnCollapsing(const Profile& profile, const boost::optional<Point>& placement) {
    const bool keeps_v0 = *placement == profile.p0();
    const Simplification_vertex removed = keeps_v0 ? profile.v1() : profile.v0();
    kept_input_vertex_ = state_(keeps_v0 ? profile.v0() : profile.v1());

    one_ring(removed, mesh_, ring_);
    Removed_vertex r;
    r.vertex = state_(removed);
    ring_positions_.clear();
    for (auto u : ring_) {
      r.ring.push_back(state_(u));
      ring_positions_.push_back(to_row(mesh_.point(u)));
    }
    auto coordinates = compute_pyramid_coordinates(to_row(mesh_.point(removed)), ring_positions_);
    // The placement keeps every vertex whose ring is invalid, so this cannot fail.
    if (!coordinates)
      throw std::logic_error("mesh hierarchy: a collapse removed a vertex with an invalid ring");
    r.coordinates = std::move(*coordinates);
    history_.removals.push_back(std::move(r));
  }

  template <class Profile>
  void OnCollapsed(const Profile&, Simplification_vertex kept) {
    state_.input_vertex[std::size_t(kept)] = kept_input_vertex_;
    const unsigned stamp = ++state_.last_stamp;
    state_.ring_stamp[std::size_t(kept)] = stamp;
    for (auto u : vertices_around_target(mesh_.halfedge(kept), mesh_))
      state_.ring_stamp[std::size_t(u)] = stamp;
    --history_.vertex_count;
    const std::size_t level = history_.level_ends.size();
    if (level < level_sizes_.size() && history_.vertex_count == std::size_t(level_sizes_[level]))
      record_level();
  }

private:
  void record_level() {
    history_.level_ends.push_back(history_.removals.size());
    Surface_mesh_flows::Face_matrix F(Eigen::Index(mesh_.number_of_faces()), 3);
    Eigen::Index row = 0;
    for (auto f : mesh_.faces()) {
      int c = 0;
      for (auto v : vertices_around_face(mesh_.halfedge(f), mesh_)) F(row, c++) = state_(v);
      ++row;
    }
    history_.level_faces.push_back(std::move(F));
  }

  const Simplification_mesh& mesh_;
  Vertex_state& state_;
  const std::vector<int>& level_sizes_;
  Collapse_history& history_;
  int kept_input_vertex_ = -1;
  std::vector<Simplification_vertex> ring_;
  std::vector<Eigen::RowVector3d> ring_positions_;
};

}  // namespace internal
}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
