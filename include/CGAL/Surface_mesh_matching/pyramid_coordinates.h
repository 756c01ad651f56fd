// SPDX-License-Identifier: LGPL-3.0-or-later
// Pyramid coordinates of a vertex with respect to its 1-ring, and the reconstruction of the
// vertex from a moved ring (SPEC 4, text 3.5.2.2, after Sheffer and Kraevoy 2004).
#ifndef CGAL_SURFACE_MESH_MATCHING_PYRAMID_COORDINATES_H
#define CGAL_SURFACE_MESH_MATCHING_PYRAMID_COORDINATES_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>
#include <CGAL/Surface_mesh_matching/internal/projected_ring.h>

#include <CGAL/Barycentric_coordinates_2/Mean_value_coordinates_2.h>
#include <CGAL/Convex_hull_traits_adapter_2.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/property_map.h>

#include <iterator>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

namespace CGAL {
namespace Surface_mesh_matching {

/// Pyramid coordinates psi(v) = {(w_0, ..., w_{k-1}), beta} of a vertex v with respect to its
/// ordered 1-ring v_0..v_{k-1} (counter-clockwise seen from outside):
///
///   p_b = (1/k) sum_i v_i,    n = normalize(sum_i (v_i - p_b) x (v_{i+1} - p_b))
///   (the area-weighted normal of the fan (v_i, v_{i+1}, p_b)); v', v'_i = projections onto
///   the plane through p_b with normal n;  h = (v - v').n;  l = (1/k) sum_i |v'_i - v'|;
///   beta = h / l;  w = mean value coordinates of v' in the projected ring, where the concave
///   ring vertices get weight 0.
///
/// "Concave" follows the text's rule of discarding reflex ring vertices until the polygon is
/// convex: for a ring that is star-shaped with respect to v' this leaves the convex hull of the
/// projected ring, so w are the mean value coordinates of v' in that hull (all w_i >= 0,
/// sum 1) and they reproduce v' exactly.
struct Pyramid_coordinates {
  std::vector<double> weights;  ///< one per ring vertex, in ring order; 0 for concave ones
  double normal_offset = 0;     ///< beta = h / l
};

/// A mesh vertex with its 1-ring (vertex indices, counter-clockwise seen from outside) and its
/// pyramid coordinates with respect to that ring: how the mesh hierarchy records each vertex a
/// collapse removes, at the time it is removed.
struct Removed_vertex {
  int vertex;
  std::vector<int> ring;
  Pyramid_coordinates coordinates;
};

/// Whether the projected 1-ring of `v` is star-shaped with respect to v': every projected fan
/// triangle (v', v'_i, v'_{i+1}) turns strictly counter-clockwise about n (exact orientation
/// predicate on the projected doubles). Only then is the ring a simple polygon around v' and
/// its mean value coordinates valid; a degenerate ring (n undefined) is not star-shaped.
inline bool is_projected_ring_star_shaped(const Eigen::RowVector3d& v,
                                          const std::vector<Eigen::RowVector3d>& ring) {
  if (ring.size() < 3) return false;
  const internal::Projected_ring projection(ring);
  return projection.is_star_shaped_around(projection.project(v));
}

/// The pyramid coordinates of `v` with respect to `ring` (k >= 3 positions, counter-clockwise
/// seen from outside), or nothing when the projected ring is not star-shaped with respect to
/// v' (`is_projected_ring_star_shaped()`). Cost O(k log k).
inline std::optional<Pyramid_coordinates> compute_pyramid_coordinates(
    const Eigen::RowVector3d& v, const std::vector<Eigen::RowVector3d>& ring) {
  using Point_2 = internal::Projected_ring::Point_2;
  if (ring.size() < 3) return std::nullopt;
  const internal::Projected_ring projection(ring);
  const Point_2 query = projection.project(v);
  if (!projection.is_star_shaped_around(query)) return std::nullopt;

  // Convex hull of the projected ring, as ring indices in counter-clockwise order; the ring
  // vertices left out are the concave ones.
  std::vector<std::size_t> indices(ring.size());
  std::iota(indices.begin(), indices.end(), std::size_t(0));
  std::vector<std::size_t> hull;
  const auto point_of_index = CGAL::make_property_map(projection.points());
  CGAL::convex_hull_2(indices.begin(), indices.end(), std::back_inserter(hull),
                      CGAL::Convex_hull_traits_adapter_2<internal::Projected_ring::Kernel,
                                                         decltype(point_of_index)>(point_of_index));
  std::vector<Point_2> hull_points;
  hull_points.reserve(hull.size());
  for (std::size_t i : hull) hull_points.push_back(projection.points()[i]);
  std::vector<double> hull_weights;
  hull_weights.reserve(hull.size());
  CGAL::Barycentric_coordinates::mean_value_coordinates_2(hull_points, query,
                                                          std::back_inserter(hull_weights));

  Pyramid_coordinates c;
  c.weights.assign(ring.size(), 0.0);
  for (std::size_t j = 0; j < hull.size(); ++j) c.weights[hull[j]] = hull_weights[j];
  const Eigen::RowVector3d v_projected = projection.project_in_space(v);
  c.normal_offset =
      (v - v_projected).dot(projection.normal()) / projection.mean_distance_to(v_projected);
  return c;
}

/// Position of a vertex with pyramid coordinates `c` with respect to a (moved) ring of the same
/// size: v = sum_i w_i v'_i + beta l n, with p_b, n, the projections v'_i and l recomputed from
/// `ring`. The projected v'_i are used where the text writes v_i: sum_i w_i v_i would add the
/// weighted normal offsets of the ring vertices to h, and the undeformed ring would not give v
/// back. Exact (to rounding) for the ring `c` was computed from, covariant under rigid motions
/// and uniform scalings of the ring. A degenerate ring (vanishing fan normal) gives
/// sum_i w_i v_i. Cost O(k).
/// \throws Surface_mesh_flows::Invalid_input when the ring size differs from the weights'.
inline Eigen::RowVector3d reconstruct_from_pyramid_coordinates(
    const std::vector<Eigen::RowVector3d>& ring, const Pyramid_coordinates& c) {
  if (ring.size() != c.weights.size() || ring.empty())
    throw Surface_mesh_flows::Invalid_input(
        "pyramid coordinates: " + std::to_string(c.weights.size()) + " weights for a ring of " +
        std::to_string(ring.size()) + " vertices");
  const internal::Projected_ring projection(ring);
  Eigen::RowVector3d v_projected = Eigen::RowVector3d::Zero();
  for (std::size_t i = 0; i < ring.size(); ++i)
    v_projected += c.weights[i] * projection.projected_vertex(i);
  return v_projected +
         c.normal_offset * projection.mean_distance_to(v_projected) * projection.normal();
}

}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
