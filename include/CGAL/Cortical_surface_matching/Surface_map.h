// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_CORTICAL_SURFACE_MATCHING_SURFACE_MAP_H
#define CGAL_CORTICAL_SURFACE_MATCHING_SURFACE_MAP_H

#include <CGAL/Cortical_surface_matching/internal/Located_mesh.h>

#include <array>
#include <vector>

namespace CGAL {
namespace Cortical_surface_matching {

/// A point of a triangle surface: face `face` (a row of the face matrix), its corner vertex
/// indices `corners` and barycentric weights `weights` (>= 0, summing to 1), point =
/// sum_c weights[c] V.row(corners[c]).
struct Surface_point {
  int face = -1;
  std::array<int, 3> corners{};
  std::array<double, 3> weights{};
};

/// Locates each row of `points` (n x 3) on the triangle surface (V, F) at its closest point
/// (text 4.3, step 3: "each deformed template vertex located on the flattened subject").
/// Returns n surface points. Cost: O(F log F) for the AABB tree, then O(log F) per point
/// (typical). \throws Surface_mesh_flows::Invalid_input if (V, F) is not a manifold triangle surface.
inline std::vector<Surface_point> locate_points(const Surface_mesh_flows::Vertex_matrix& points,
                                                const Surface_mesh_flows::Vertex_matrix& V,
                                                const Surface_mesh_flows::Face_matrix& F) {
  const internal::Located_mesh surface(V, F, "the surface points are located on");
  std::vector<Surface_point> located(std::size_t(points.rows()));
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    Surface_point& s = located[std::size_t(i)];
    surface.locate(points.row(i), s.face, s.corners, s.weights);
  }
  return located;
}

/// The same surface points evaluated on positions `V` of a surface with the same connectivity
/// (the flattened and the original subject: S' -> T' -> T): row i = sum_c w_c V.row(corner_c).
/// Cost O(n).
inline Surface_mesh_flows::Vertex_matrix evaluate_points(const std::vector<Surface_point>& located,
                                                         const Surface_mesh_flows::Vertex_matrix& V) {
  Surface_mesh_flows::Vertex_matrix out(Eigen::Index(located.size()), 3);
  for (std::size_t i = 0; i < located.size(); ++i) {
    Eigen::RowVector3d p = Eigen::RowVector3d::Zero();
    for (int c = 0; c < 3; ++c) {
      const int v = located[i].corners[std::size_t(c)];
      if (v < 0 || v >= V.rows())
        throw Surface_mesh_flows::Invalid_input("evaluate_points: a surface point refers to vertex " +
                                                std::to_string(v) + " of a surface with " +
                                                std::to_string(V.rows()) + " vertices");
      p += located[i].weights[std::size_t(c)] * V.row(v);
    }
    out.row(Eigen::Index(i)) = p;
  }
  return out;
}

}  // namespace Cortical_surface_matching
}  // namespace CGAL

#endif
