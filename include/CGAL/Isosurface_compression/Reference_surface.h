// SPDX-License-Identifier: LGPL-3.0-or-later
// A decoded reference frame, what P- and B-frames are predicted from (lattice units): its sign
// grid, decoded mesh, vertex normals (area-weighted triangle normals: for a triangle
// (a, b, c), (b - a) x (c - a) added to each corner, then normalized), the triangles around
// each vertex and a table from grid cells to their vertices (internal/Cell_vertex_table.h).
// Sequence_decoder keeps two; decode_frame() takes one for a P-frame, two for a B-frame.
#ifndef CGAL_ISOSURFACE_COMPRESSION_REFERENCE_SURFACE_H
#define CGAL_ISOSURFACE_COMPRESSION_REFERENCE_SURFACE_H

#include <CGAL/Isosurface_compression/Sign_grid.h>
#include <CGAL/Isosurface_compression/Sign_octree.h>
#include <CGAL/Isosurface_compression/internal/Cell_vertex_table.h>
#include <CGAL/Isosurface_compression/internal/Contouring.h>

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {

class Reference_surface {
public:
  Reference_surface() = default;
  /// `cells`: the crossed grid cells of `signs` in stream order; `surface`: the decoded
  /// mesh, one point per (cell, patch) in that order.
  Reference_surface(const Sign_grid& signs, const std::vector<Cell_key>& cells, Triangle_soup surface)
      : Reference_surface(signs, internal::Cell_vertices(signs, cells), std::move(surface)) {}
  /// The same from the Cell_vertices of those cells (built by the frame's decoder).
  Reference_surface(Sign_grid signs, internal::Cell_vertices cells, Triangle_soup surface)
      : signs_(std::move(signs)), surface_(std::move(surface)), cells_(std::move(cells)) {
    using internal::Vec3;
    normals_.assign(surface_.points.size(), Vec3{{0, 0, 0}});
    for (const auto& t : surface_.triangles) {
      const Vec3 a = internal::minus(surface_.points[t[1]], surface_.points[t[0]]);
      const Vec3 b = internal::minus(surface_.points[t[2]], surface_.points[t[0]]);
      const Vec3 n = internal::cross(a, b);
      for (std::uint32_t v : t)
        for (int k = 0; k < 3; ++k) normals_[v][k] += n[k];
    }
    for (Vec3& n : normals_) {
      const double l = std::sqrt(internal::dot(n, n));
      if (l > 0)
        for (double& x : n) x /= l;
    }
    ring_start_.assign(surface_.points.size() + 1, 0);
    for (const auto& t : surface_.triangles)
      for (std::uint32_t v : t) ++ring_start_[v + 1];
    for (std::size_t i = 1; i < ring_start_.size(); ++i) ring_start_[i] += ring_start_[i - 1];
    ring_.resize(ring_start_.back());
    std::vector<std::uint32_t> fill(ring_start_.begin(), ring_start_.end() - 1);
    for (std::uint32_t f = 0; f < surface_.triangles.size(); ++f)
      for (std::uint32_t v : surface_.triangles[f]) ring_[fill[v]++] = f;
  }

  const Sign_grid& signs() const { return signs_; }
  const Triangle_soup& surface() const { return surface_; }
  const std::vector<internal::Vec3>& normals() const { return normals_; }
  const internal::Cell_vertex_table& table() const { return cells_.table(); }
  /// Calls visit(triangle) for the triangles incident to vertex v.
  template <class Visit>
  void for_each_incident_triangle(std::uint32_t v, Visit&& visit) const {
    for (std::uint32_t i = ring_start_[v]; i < ring_start_[v + 1]; ++i) visit(surface_.triangles[ring_[i]]);
  }

private:
  Sign_grid signs_;
  Triangle_soup surface_;
  std::vector<internal::Vec3> normals_;
  std::vector<std::uint32_t> ring_start_, ring_;
  internal::Cell_vertices cells_;
};

}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
