// SPDX-License-Identifier: LGPL-3.0-or-later
// A multiresolution hierarchy of a triangle mesh by half-edge collapses, and the
// reconstruction of finer levels from moved coarse ones by pyramid coordinates (SPEC 4,
// text 3.5.2).
#ifndef CGAL_SURFACE_MESH_MATCHING_MESH_HIERARCHY_H
#define CGAL_SURFACE_MESH_MATCHING_MESH_HIERARCHY_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>
#include <CGAL/Surface_mesh_flows/mesh_matrices.h>
#include <CGAL/Surface_mesh_matching/internal/Half_edge_collapse.h>
#include <CGAL/Surface_mesh_matching/pyramid_coordinates.h>

#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

namespace CGAL {
namespace Surface_mesh_matching {

/// Settings of `build_mesh_hierarchy()`; every field has a working default.
struct Hierarchy_options {
  /// Each coarse level keeps this fraction of the vertices of the level below it (the text
  /// keeps 10%). In (0, 1).
  double level_ratio = 0.1;
  /// Number of coarse levels above the input. 0 chooses it: levels are added while the next
  /// one keeps at least `minimum_coarse_vertices` vertices (none for a small mesh) and the
  /// simplification can reach it.
  int coarse_levels = 0;
  /// Smallest level the automatic choice of `coarse_levels` accepts. At least 4.
  int minimum_coarse_vertices = 200;
  /// Vertex counts of the coarse levels, finest first, strictly decreasing, each at least 4;
  /// when given, they replace `level_ratio` and `coarse_levels`.
  std::vector<int> level_sizes;
  /// The cost of removing a part-boundary vertex (one with a neighbour of another label) is
  /// multiplied by this factor, so joints keep enough vertices to bend. >= 1; 1 turns it off.
  double part_boundary_importance = 100;
  /// Vertices that are never removed (landmarks, constrained vertices): in every level.
  std::vector<int> protected_vertices;
};

/// Levels 0 (the input) to `coarsest_level()` of a triangle mesh simplified by half-edge
/// collapses, with what is needed to go back down: each coarse level's vertices are a subset
/// of the level below (they keep their input positions), and every vertex removed between
/// level k-1 and level k has pyramid coordinates with respect to its 1-ring at removal time,
/// whose vertices are all in level k-1. Built by `build_mesh_hierarchy()`.
///
/// Vertex numbering: level k numbers its vertices 0..n_k-1 in increasing order of their input
/// index (`vertex_indices()`); faces and positions of a level use that numbering.
class Mesh_hierarchy {
public:
  using Vertex_matrix = Surface_mesh_flows::Vertex_matrix;
  using Face_matrix = Surface_mesh_flows::Face_matrix;

  /// The input and the coarse levels.
  std::size_t number_of_levels() const { return levels_.size(); }
  std::size_t coarsest_level() const { return levels_.size() - 1; }
  std::size_t number_of_vertices(std::size_t level) const { return at(level).vertices.size(); }

  /// F_k x 3 faces of a level in its own vertex numbering, counter-clockwise like the input.
  const Face_matrix& faces(std::size_t level) const { return at(level).faces; }
  /// The input index of each vertex of a level (increasing).
  const std::vector<int>& vertex_indices(std::size_t level) const { return at(level).vertices; }
  /// The index in `level` of the input vertex `input_vertex`, -1 if it was removed below it.
  int index_in_level(std::size_t level, int input_vertex) const {
    const Level& l = at(level);
    if (input_vertex < 0 || std::size_t(input_vertex) >= l.index_of_input.size())
      throw Surface_mesh_flows::Invalid_input(
          "mesh hierarchy: vertex " + std::to_string(input_vertex) + " is not an input vertex (" +
          std::to_string(l.index_of_input.size()) + " vertices)");
    return l.index_of_input[std::size_t(input_vertex)];
  }
  /// For each vertex of `level` >= 1, its index in level - 1.
  const std::vector<int>& indices_in_finer_level(std::size_t level) const {
    return coarse(level, "indices_in_finer_level").indices_in_finer;
  }
  /// The vertices removed between level - 1 and `level` >= 1, in removal order, with their
  /// rings and pyramid coordinates (input indices).
  const std::vector<Removed_vertex>& removed_vertices(std::size_t level) const {
    return coarse(level, "removed_vertices").removed;
  }

  /// Rows of a per-input-vertex matrix (positions, a vector field) for the vertices of `level`.
  Vertex_matrix restrict_to_level(std::size_t level, const Vertex_matrix& per_input_vertex) const {
    check_input_size(per_input_vertex.rows(), "restrict_to_level");
    const Level& l = at(level);
    Vertex_matrix out(Eigen::Index(l.vertices.size()), 3);
    for (std::size_t j = 0; j < l.vertices.size(); ++j)
      out.row(Eigen::Index(j)) = per_input_vertex.row(l.vertices[j]);
    return out;
  }
  /// Entries of per-input-vertex data (labels, flags) for the vertices of `level`.
  template <class T>
  std::vector<T> restrict_to_level(std::size_t level,
                                   const std::vector<T>& per_input_vertex) const {
    check_input_size(Eigen::Index(per_input_vertex.size()), "restrict_to_level");
    const Level& l = at(level);
    std::vector<T> out;
    out.reserve(l.vertices.size());
    for (int i : l.vertices) out.push_back(per_input_vertex[std::size_t(i)]);
    return out;
  }
  /// The input positions of the vertices of a level (the undeformed level).
  Vertex_matrix positions(std::size_t level) const {
    return restrict_to_level(level, input_positions_);
  }
  /// The part labels of the vertices of a level; empty when the hierarchy was built without.
  std::vector<int> labels(std::size_t level) const {
    return labels_.empty() ? labels_ : restrict_to_level(level, labels_);
  }

  /// Positions of level - 1 from positions `X` (n_level x 3) of `level` >= 1: the vertices of
  /// `level` keep their positions, the removed ones are re-inserted in reverse removal order
  /// by `reconstruct_from_pyramid_coordinates()` from their rings. Exact for the undeformed
  /// level; a rigid motion or uniform scaling of X moves the result the same way. O(n_{level-1}).
  Vertex_matrix refine(std::size_t level, const Vertex_matrix& X) const {
    const Level& c = coarse(level, "refine");
    if (std::size_t(X.rows()) != c.vertices.size())
      throw Surface_mesh_flows::Invalid_input("mesh hierarchy: refine(" + std::to_string(level) +
                                              ") expects " + std::to_string(c.vertices.size()) +
                                              " positions, got " + std::to_string(X.rows()));
    if (!X.allFinite())
      throw Surface_mesh_flows::Invalid_input("mesh hierarchy: refine(" + std::to_string(level) +
                                              ") got a non-finite coordinate");
    const Level& f = levels_[level - 1];
    Vertex_matrix Y(Eigen::Index(f.vertices.size()), 3);
    for (std::size_t j = 0; j < c.vertices.size(); ++j)
      Y.row(c.indices_in_finer[j]) = X.row(Eigen::Index(j));
    std::vector<Eigen::RowVector3d> ring;
    for (auto r = c.removed.rbegin(); r != c.removed.rend(); ++r) {
      ring.clear();
      for (int u : r->ring) ring.push_back(Y.row(f.index_of_input[std::size_t(u)]));
      Y.row(f.index_of_input[std::size_t(r->vertex)]) =
          reconstruct_from_pyramid_coordinates(ring, r->coordinates);
    }
    return Y;
  }
  /// Positions of the input mesh from positions of `level`: `refine()` down to level 0.
  Vertex_matrix refine_to_finest(std::size_t level, const Vertex_matrix& X) const {
    at(level);  // checks the level
    Vertex_matrix Y = X;
    for (std::size_t k = level; k > 0; --k) Y = refine(k, Y);
    return Y;
  }

private:
  friend Mesh_hierarchy build_mesh_hierarchy(const Vertex_matrix&, const Face_matrix&,
                                             const Hierarchy_options&, const std::vector<int>&);

  Mesh_hierarchy() = default;

  struct Level {
    Face_matrix faces;
    std::vector<int> vertices;          // input index of each vertex
    std::vector<int> index_of_input;    // index in this level of each input vertex, -1 if absent
    std::vector<int> indices_in_finer;  // index in the level below of each vertex
    std::vector<Removed_vertex> removed;
  };

  const Level& at(std::size_t level) const {
    if (level >= levels_.size())
      throw Surface_mesh_flows::Invalid_input("mesh hierarchy: no level " + std::to_string(level) +
                                              " (levels 0 to " + std::to_string(coarsest_level()) +
                                              ")");
    return levels_[level];
  }
  const Level& coarse(std::size_t level, const char* what) const {
    if (level == 0)
      throw Surface_mesh_flows::Invalid_input(std::string("mesh hierarchy: ") + what +
                                              " needs a coarse level (1 or more), got level 0");
    return at(level);
  }
  void check_input_size(Eigen::Index rows, const char* what) const {
    if (rows != input_positions_.rows())
      throw Surface_mesh_flows::Invalid_input(
          std::string("mesh hierarchy: ") + what + " expects one entry per input vertex (" +
          std::to_string(input_positions_.rows()) + "), got " + std::to_string(rows));
  }

  std::vector<Level> levels_;
  Vertex_matrix input_positions_;
  std::vector<int> labels_;
};

namespace internal {

// Vertex counts of the coarse levels asked for by the options, checked.
inline std::vector<int> hierarchy_level_sizes(int input_vertices, const Hierarchy_options& o) {
  using Surface_mesh_flows::Invalid_input;
  constexpr int smallest = 4;  // a tetrahedron
  std::vector<int> sizes;
  if (!o.level_sizes.empty()) {
    int previous = input_vertices;
    for (int size : o.level_sizes) {
      if (size < smallest || size >= previous)
        throw Invalid_input("mesh hierarchy: level sizes must decrease from the input's " +
                            std::to_string(input_vertices) + " vertices and stay at least " +
                            std::to_string(smallest) + "; got " + std::to_string(size) + " after " +
                            std::to_string(previous));
      sizes.push_back(previous = size);
    }
    return sizes;
  }
  if (!(o.level_ratio > 0 && o.level_ratio < 1))
    throw Invalid_input("mesh hierarchy: level_ratio must be in (0, 1), got " +
                        std::to_string(o.level_ratio));
  if (o.coarse_levels < 0)
    throw Invalid_input("mesh hierarchy: coarse_levels must be 0 (automatic) or more, got " +
                        std::to_string(o.coarse_levels));
  if (o.coarse_levels == 0 && o.minimum_coarse_vertices < smallest)
    throw Invalid_input("mesh hierarchy: minimum_coarse_vertices must be at least " +
                        std::to_string(smallest) + ", got " +
                        std::to_string(o.minimum_coarse_vertices));
  for (int previous = input_vertices;;) {
    const int size = int(std::lround(o.level_ratio * previous));
    if (o.coarse_levels == 0) {
      if (size < o.minimum_coarse_vertices || size >= previous) break;
    } else if (int(sizes.size()) == o.coarse_levels) {
      break;
    } else if (size < smallest || size >= previous) {
      throw Invalid_input("mesh hierarchy: a mesh of " + std::to_string(input_vertices) +
                          " vertices is too small for " + std::to_string(o.coarse_levels) +
                          " levels of ratio " + std::to_string(o.level_ratio) + ": level " +
                          std::to_string(sizes.size() + 1) + " would have " + std::to_string(size) +
                          " vertices (at least " + std::to_string(smallest) + ")");
    }
    sizes.push_back(previous = size);
  }
  return sizes;
}

// The Surface_mesh of (V, F), whose vertex i is row i of V, after the checks of
// extract_mesh_matrices() and those only the construction sees.
inline Simplification_mesh hierarchy_input_mesh(const Surface_mesh_flows::Vertex_matrix& V,
                                                const Surface_mesh_flows::Face_matrix& F) {
  using Surface_mesh_flows::Invalid_input;
  if (V.rows() == 0 || F.rows() == 0)
    throw Invalid_input("mesh hierarchy: the mesh is empty (no vertices or no faces)");
  Simplification_mesh mesh;
  mesh.reserve(Simplification_mesh::size_type(V.rows()),
               Simplification_mesh::size_type(3 * F.rows() / 2),
               Simplification_mesh::size_type(F.rows()));
  for (Eigen::Index i = 0; i < V.rows(); ++i) mesh.add_vertex({V(i, 0), V(i, 1), V(i, 2)});
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int c = 0; c < 3; ++c)
      if (F(f, c) < 0 || F(f, c) >= V.rows())
        throw Invalid_input("mesh hierarchy: face " + std::to_string(f) + " has vertex index " +
                            std::to_string(F(f, c)) + ", outside 0.." +
                            std::to_string(V.rows() - 1));
    const Simplification_vertex a(F(f, 0)), b(F(f, 1)), c(F(f, 2));
    if (a == b || b == c || c == a)
      throw Invalid_input("mesh hierarchy: face " + std::to_string(f) + " repeats a vertex");
    if (mesh.add_face(a, b, c) == Simplification_mesh::null_face())
      throw Invalid_input("mesh hierarchy: face " + std::to_string(f) +
                          " makes the mesh non-manifold (an edge in more than two faces, a "
                          "non-manifold vertex, or neighbours with opposite orientations)");
  }
  for (auto v : mesh.vertices())
    if (mesh.is_isolated(v))
      throw Invalid_input("mesh hierarchy: vertex " + std::to_string(std::size_t(v)) +
                          " is in no face");
  Surface_mesh_flows::Vertex_matrix checked_V;
  Surface_mesh_flows::Face_matrix checked_F;
  Surface_mesh_flows::extract_mesh_matrices(mesh, checked_V, checked_F);
  return mesh;
}

// Which vertices may be removed and how much each removal costs extra.
inline Vertex_rules hierarchy_vertex_rules(const Simplification_mesh& mesh,
                                           const Hierarchy_options& o,
                                           const std::vector<int>& labels) {
  using Surface_mesh_flows::Invalid_input;
  const std::size_t n = mesh.number_of_vertices();
  if (!labels.empty() && labels.size() != n)
    throw Invalid_input("mesh hierarchy: " + std::to_string(labels.size()) +
                        " part labels for a mesh of " + std::to_string(n) + " vertices");
  if (!(o.part_boundary_importance >= 1) || !std::isfinite(o.part_boundary_importance))
    throw Invalid_input(
        "mesh hierarchy: part_boundary_importance must be finite and at least 1, got " +
        std::to_string(o.part_boundary_importance));
  Vertex_rules rules;
  rules.removable.assign(n, 1);
  rules.importance.assign(n, 1.0);
  rules.labels = labels;
  for (int i : o.protected_vertices) {
    if (i < 0 || std::size_t(i) >= n)
      throw Invalid_input("mesh hierarchy: protected vertex " + std::to_string(i) +
                          " is not a vertex (0.." + std::to_string(n - 1) + ")");
    rules.removable[std::size_t(i)] = 0;
  }
  // A border vertex has no closed ring to take pyramid coordinates in.
  for (auto v : mesh.vertices())
    if (mesh.is_border(v)) rules.removable[std::size_t(v)] = 0;
  if (!labels.empty())
    for (auto v : mesh.vertices())
      for (auto u : vertices_around_target(mesh.halfedge(v), mesh))
        if (labels[std::size_t(u)] != labels[std::size_t(v)]) {
          rules.importance[std::size_t(v)] = o.part_boundary_importance;
          break;
        }
  return rules;
}

}  // namespace internal

/// Simplifies a closed or open triangle mesh (V: P x 3 positions, F: faces, counter-clockwise)
/// into a hierarchy of levels by Garland-Heckbert half-edge collapses (SPEC 4, text 3.5.2.2):
/// CGAL's `edge_collapse()` with the plane quadrics, a placement that keeps the endpoint of
/// least cost (the kept vertex does not move), and these rules:
/// - cost(remove r, keep k) = importance(r) q_k^T (Q_r + Q_k) q_k, importance =
///   `part_boundary_importance` for a vertex with a neighbour of another label in `labels`
///   (one per vertex; empty: no segmentation), 1 elsewhere;
/// - r is removed into k only if its 1-ring, projected onto its plane, is star-shaped with
///   respect to r (valid pyramid coordinates) and to k (the new faces do not fold over there);
/// - protected and border vertices are not removed; r goes only into a neighbour with its
///   label, so every part stays connected and adjacent parts stay adjacent;
/// - CGAL's link condition keeps the mesh manifold (and its topology), its geometric test
///   rejects strongly folded triangles.
/// The level sizes come from `options` (by default 10% of the level below, as long as at least
/// 200 vertices remain and the rules let the simplification get there). Cost O(P log P).
///
/// \throws Surface_mesh_flows::Invalid_input naming the problem: an empty mesh, a face index
///   out of range or repeated, a non-manifold edge or vertex, inconsistent orientation, an
///   isolated vertex, a non-finite coordinate, a zero-area face, labels or protected vertices
///   that do not fit the mesh, invalid options, a mesh too small for the requested levels, or a
///   requested level size (`coarse_levels` or `level_sizes`) the simplification cannot reach
///   under the rules or that is smaller than the number of protected and border vertices.
inline Mesh_hierarchy build_mesh_hierarchy(const Surface_mesh_flows::Vertex_matrix& V,
                                           const Surface_mesh_flows::Face_matrix& F,
                                           const Hierarchy_options& options = Hierarchy_options(),
                                           const std::vector<int>& labels = std::vector<int>()) {
  using Surface_mesh_flows::Invalid_input;
  namespace SMS = Surface_mesh_simplification;
  internal::Simplification_mesh mesh = internal::hierarchy_input_mesh(V, F);
  const int n = int(V.rows());
  std::vector<int> sizes = internal::hierarchy_level_sizes(n, options);
  const internal::Vertex_rules rules = internal::hierarchy_vertex_rules(mesh, options, labels);
  // The automatic choice drops the levels it cannot reach; an explicit request is refused.
  const bool automatic = options.level_sizes.empty() && options.coarse_levels == 0;
  const auto kept_anyway = std::count(rules.removable.begin(), rules.removable.end(), 0);
  if (automatic)
    while (!sizes.empty() && kept_anyway > sizes.back()) sizes.pop_back();
  if (!sizes.empty() && kept_anyway > sizes.back())
    throw Invalid_input("mesh hierarchy: " + std::to_string(kept_anyway) +
                        " vertices are protected or on the border, more than the " +
                        std::to_string(sizes.back()) + " of the coarsest level");

  internal::Collapse_history history;
  history.vertex_count = std::size_t(n);
  if (!sizes.empty()) {
    internal::Vertex_state state;
    state.input_vertex.resize(std::size_t(n));
    std::iota(state.input_vertex.begin(), state.input_vertex.end(), 0);
    state.ring_stamp.assign(std::size_t(n), state.last_stamp);
    const internal::Half_edge_collapse_policy policy(mesh, rules, state);
    const internal::History_visitor visitor(mesh, state, sizes, history);
    const std::size_t coarsest = std::size_t(sizes.back());
    const auto reached_coarsest = [&history, coarsest](const auto&, const auto&, auto, auto) {
      return history.vertex_count <= coarsest;
    };
    SMS::edge_collapse(mesh, reached_coarsest,
                       parameters::get_cost(policy).get_placement(policy).visitor(visitor));
    if (automatic) sizes.resize(history.level_ends.size());
    if (history.level_ends.size() < sizes.size())
      throw Invalid_input(
          "mesh hierarchy: level " + std::to_string(history.level_ends.size() + 1) + " of " +
          std::to_string(sizes[history.level_ends.size()]) +
          " vertices cannot be reached: the "
          "simplification stopped at " +
          std::to_string(history.vertex_count) +
          " vertices, where every remaining collapse would break manifoldness, fold a "
          "triangle, remove a protected or border vertex, or leave an invalid ring");
  }

  Mesh_hierarchy h;
  h.input_positions_ = V;
  h.labels_ = labels;
  Mesh_hierarchy::Level finest;
  finest.faces = F;
  finest.vertices.resize(std::size_t(n));
  std::iota(finest.vertices.begin(), finest.vertices.end(), 0);
  finest.index_of_input = finest.vertices;
  h.levels_.push_back(std::move(finest));
  std::size_t first_removal = 0;
  for (std::size_t k = 1; k <= sizes.size(); ++k) {
    const Mesh_hierarchy::Level& finer = h.levels_.back();
    Mesh_hierarchy::Level l;
    l.removed.assign(history.removals.begin() + std::ptrdiff_t(first_removal),
                     history.removals.begin() + std::ptrdiff_t(history.level_ends[k - 1]));
    first_removal = history.level_ends[k - 1];
    l.index_of_input = finer.index_of_input;
    for (const Removed_vertex& r : l.removed) l.index_of_input[std::size_t(r.vertex)] = -1;
    for (std::size_t i = 0; i < l.index_of_input.size(); ++i)
      if (l.index_of_input[i] >= 0) {
        l.index_of_input[i] = int(l.vertices.size());
        l.vertices.push_back(int(i));
        l.indices_in_finer.push_back(finer.index_of_input[i]);
      }
    l.faces = history.level_faces[k - 1];
    for (Eigen::Index f = 0; f < l.faces.rows(); ++f)
      for (int c = 0; c < 3; ++c) l.faces(f, c) = l.index_of_input[std::size_t(l.faces(f, c))];
    h.levels_.push_back(std::move(l));
  }
  return h;
}

/// `build_mesh_hierarchy()` of any triangle mesh, gathered by `extract_mesh_matrices()`: level
/// 0 vertex i is the vertex of index i in the vertex index map.
/// \tparam TriangleMesh a model of `FaceListGraph` and `VertexListGraph`
/// \param np optional `vertex_point_map`, `vertex_index_map`, `geom_traits`
template <class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
Mesh_hierarchy build_mesh_hierarchy(const TriangleMesh& mesh,
                                    const Hierarchy_options& options = Hierarchy_options(),
                                    const std::vector<int>& labels = std::vector<int>(),
                                    const NamedParameters& np = parameters::default_values()) {
  Surface_mesh_flows::Vertex_matrix V;
  Surface_mesh_flows::Face_matrix F;
  Surface_mesh_flows::extract_mesh_matrices(mesh, V, F, Surface_mesh_flows::Mesh_requirements(),
                                            np);
  return build_mesh_hierarchy(V, F, options, labels);
}

}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
