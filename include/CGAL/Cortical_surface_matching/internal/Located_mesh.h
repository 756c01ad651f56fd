// SPDX-License-Identifier: LGPL-3.0-or-later
// A Surface_mesh built from vertex and face matrices (face k = row k), with an AABB tree for
// closest-point queries: what locating points on a surface given as matrices needs.
#ifndef CGAL_CORTICAL_SURFACE_MATCHING_INTERNAL_LOCATED_MESH_H
#define CGAL_CORTICAL_SURFACE_MATCHING_INTERNAL_LOCATED_MESH_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/locate.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <string>
#include <vector>

namespace CGAL {
namespace Cortical_surface_matching {
namespace internal {

using Kernel = Exact_predicates_inexact_constructions_kernel;
using Mesh = Surface_mesh<Kernel::Point_3>;

inline Mesh mesh_from_matrices(const Surface_mesh_flows::Vertex_matrix& V, const Surface_mesh_flows::Face_matrix& F,
                               const std::string& name) {
  Mesh mesh;
  mesh.reserve(Mesh::size_type(V.rows()), Mesh::size_type(3 * F.rows()), Mesh::size_type(F.rows()));
  for (Eigen::Index i = 0; i < V.rows(); ++i) mesh.add_vertex(Kernel::Point_3(V(i, 0), V(i, 1), V(i, 2)));
  for (Eigen::Index k = 0; k < F.rows(); ++k) {
    if ((F.row(k).array() < 0).any() || (F.row(k).array() >= V.rows()).any())
      throw Surface_mesh_flows::Invalid_input(name + ": face " + std::to_string(k) + " refers to a missing vertex");
    const Mesh::Face_index f = mesh.add_face(Mesh::Vertex_index(std::uint32_t(F(k, 0))),
                                             Mesh::Vertex_index(std::uint32_t(F(k, 1))),
                                             Mesh::Vertex_index(std::uint32_t(F(k, 2))));
    if (f == Mesh::null_face())
      throw Surface_mesh_flows::Invalid_input(name + ": face " + std::to_string(k) +
                                              " makes the surface non-manifold or misoriented");
  }
  return mesh;
}

/// Closest points on a fixed triangle surface.
class Located_mesh {
public:
  using Primitive = AABB_face_graph_triangle_primitive<Mesh>;
  using Tree = AABB_tree<AABB_traits<Kernel, Primitive>>;

  Located_mesh(const Surface_mesh_flows::Vertex_matrix& V, const Surface_mesh_flows::Face_matrix& F,
               const std::string& name)
      : mesh_(mesh_from_matrices(V, F, name)) {
    Polygon_mesh_processing::build_AABB_tree(mesh_, tree_);
    tree_.accelerate_distance_queries();
    for (Eigen::Index k = 0; k < F.rows(); ++k)
      for (int c = 0; c < 3; ++c) mean_edge_ += (V.row(F(k, c)) - V.row(F(k, (c + 1) % 3))).norm();
    mean_edge_ /= double(std::max<Eigen::Index>(1, 3 * F.rows()));
  }

  /// Whether the normal of `face` points the way of n (positive dot product).
  bool faces(int face, const Eigen::RowVector3d& n) const {
    const Mesh::Halfedge_index h = mesh_.halfedge(Mesh::Face_index(std::uint32_t(face)));
    const Kernel::Vector_3 normal = CGAL::cross_product(mesh_.point(mesh_.target(h)) - mesh_.point(mesh_.source(h)),
                                                        mesh_.point(mesh_.target(mesh_.next(h))) - mesh_.point(mesh_.target(h)));
    return normal.x() * n(0) + normal.y() * n(1) + normal.z() * n(2) > 0;
  }

  /// As `locate()`, but when the closest face turns its back on the normal n (the closest point
  /// lies on the far wall of a fold), the closest face facing n within 2 d + 2 h (d the closest
  /// distance, h the mean edge length) instead; the closest face when there is none.
  void locate_facing(const Eigen::RowVector3d& p, const Eigen::RowVector3d& n, int& face, std::array<int, 3>& corners,
                     std::array<double, 3>& weights) const {
    locate(p, face, corners, weights);
    if (faces(face, n)) return;
    const Kernel::Point_3 q(p(0), p(1), p(2));
    const double r = 2 * std::sqrt(tree_.squared_distance(q)) + 2 * mean_edge_;
    std::vector<typename Tree::Primitive_id> candidates;
    tree_.all_intersected_primitives(Bbox_3(p(0) - r, p(1) - r, p(2) - r, p(0) + r, p(1) + r, p(2) + r),
                                     std::back_inserter(candidates));
    double best = r * r;
    Mesh::Face_index chosen;
    Kernel::Point_3 chosen_point;
    for (Mesh::Face_index f : candidates) {
      if (!faces(int(f), n)) continue;
      const Mesh::Halfedge_index h = mesh_.halfedge(f);
      const Kernel::Triangle_3 t(mesh_.point(mesh_.source(h)), mesh_.point(mesh_.target(h)),
                                 mesh_.point(mesh_.target(mesh_.next(h))));
      const Kernel::Point_3 c = Kernel::Construct_projected_point_3()(t, q);
      const double d = CGAL::squared_distance(c, q);
      if (d < best) {
        best = d;
        chosen = f;
        chosen_point = c;
      }
    }
    if (chosen == Mesh::null_face()) return;
    const auto location = Polygon_mesh_processing::locate_in_face(chosen_point, chosen, mesh_);
    face = int(chosen);
    const Mesh::Halfedge_index h = mesh_.halfedge(chosen);
    corners = {int(mesh_.source(h)), int(mesh_.target(h)), int(mesh_.target(mesh_.next(h)))};
    // the projection lies in the face: clamp the rounding of its coordinates
    double total = 0;
    for (int c = 0; c < 3; ++c) total += weights[std::size_t(c)] = std::max(0.0, location.second[std::size_t(c)]);
    for (double& w : weights) w /= total;
  }

  /// Face, its three vertex indices and the barycentric weights of the closest point to p.
  void locate(const Eigen::RowVector3d& p, int& face, std::array<int, 3>& corners, std::array<double, 3>& weights) const {
    const auto location = Polygon_mesh_processing::locate_with_AABB_tree(Kernel::Point_3(p(0), p(1), p(2)), tree_, mesh_);
    face = int(location.first);
    const Mesh::Halfedge_index h = mesh_.halfedge(location.first);
    corners = {int(mesh_.source(h)), int(mesh_.target(h)), int(mesh_.target(mesh_.next(h)))};
    for (int c = 0; c < 3; ++c) weights[std::size_t(c)] = location.second[std::size_t(c)];
  }
  /// |p - closest point|.
  double distance(const Eigen::RowVector3d& p) const {
    return std::sqrt(tree_.squared_distance(Kernel::Point_3(p(0), p(1), p(2))));
  }
  const Mesh& mesh() const { return mesh_; }

private:
  Mesh mesh_;
  Tree tree_;
  double mean_edge_ = 0;
};

}  // namespace internal
}  // namespace Cortical_surface_matching
}  // namespace CGAL

#endif
