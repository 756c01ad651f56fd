// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_CORTICAL_SURFACE_MATCHING_SURFACE_MAP_H
#define CGAL_CORTICAL_SURFACE_MATCHING_SURFACE_MAP_H

#include <CGAL/Cortical_surface_matching/internal/Located_mesh.h>
#include <CGAL/Surface_mesh_matching/internal/parallel_for.h>

#include <algorithm>
#include <array>
#include <string>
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
/// (typical), the points in parallel with TBB. \throws Surface_mesh_flows::Invalid_input if (V, F) is not a manifold triangle surface.
/// With `normals` (n x 3, e.g. the vertex normals of the surface the points are the vertices of),
/// a point whose closest face turns its back on its normal (the far wall of a fold: mapping
/// neighbouring points onto the two walls flips the triangles between them) is located on the
/// closest face facing its normal nearby instead (within twice the closest distance plus two
/// mean edge lengths; else the closest face). Surfaces oriented against each other (most
/// closest faces turned away) have their normals reversed first.
inline std::vector<Surface_point> locate_points(const Surface_mesh_flows::Vertex_matrix& points,
                                                const Surface_mesh_flows::Vertex_matrix& V,
                                                const Surface_mesh_flows::Face_matrix& F,
                                                const Surface_mesh_flows::Vertex_matrix& normals = {}) {
  if (normals.size() > 0 && normals.rows() != points.rows())
    throw Surface_mesh_flows::Invalid_input("locate_points: " + std::to_string(normals.rows()) + " normals for " +
                                            std::to_string(points.rows()) + " points");
  const internal::Located_mesh surface(V, F, "the surface points are located on");
  std::vector<Surface_point> located(std::size_t(points.rows()));
  std::vector<char> turned_away(located.size(), 0);
  Surface_mesh_matching::internal::parallel_for(located.size(), [&](std::size_t i) {
    Surface_point& s = located[i];
    surface.locate(points.row(Eigen::Index(i)), s.face, s.corners, s.weights);
    if (normals.size() > 0) turned_away[i] = !surface.faces(s.face, normals.row(Eigen::Index(i)));
  });
  if (normals.size() == 0) return located;
  const std::size_t away = std::size_t(std::count(turned_away.begin(), turned_away.end(), 1));
  const double orientation = 2 * away > located.size() ? -1 : 1;
  Surface_mesh_matching::internal::parallel_for(located.size(), [&](std::size_t i) {
    if (bool(turned_away[i]) == (orientation > 0)) {
      Surface_point& s = located[i];
      surface.locate_facing(points.row(Eigen::Index(i)), orientation * normals.row(Eigen::Index(i)), s.face,
                            s.corners, s.weights);
    }
  });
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
