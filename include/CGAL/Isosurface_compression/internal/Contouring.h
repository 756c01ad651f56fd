// SPDX-License-Identifier: LGPL-3.0-or-later
// The dual-contouring machinery shared by the extractor and the decoder: vertices per
// (cell, patch), one quad per crossed lattice edge, split into two triangles.
#ifndef CGAL_ISOSURFACE_COMPRESSION_INTERNAL_CONTOURING_H
#define CGAL_ISOSURFACE_COMPRESSION_INTERNAL_CONTOURING_H

#include <CGAL/Isosurface_compression/Sign_octree.h>
#include <CGAL/Isosurface_compression/internal/Cell_tables.h>
#include <CGAL/Isosurface_compression/internal/Cell_vertex_table.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {

/// An indexed triangle mesh, outward-oriented (counter-clockwise seen from outside).
struct Triangle_soup {
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

namespace internal {

inline double squared_distance(const Vec3& a, const Vec3& b) {
  return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
         (a[2] - b[2]) * (a[2] - b[2]);
}
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 minus(const Vec3& a, const Vec3& b) { return {{a[0] - b[0], a[1] - b[1], a[2] - b[2]}}; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}

/// Calls visit(cell_index, origin, config, patch) for every vertex in stream order: cells in
/// the order given, patches in table order.
template <class Visit>
void for_each_cell_vertex(const Sign_grid& g, const std::vector<Cell_key>& cells,
                          std::uint32_t size, Visit&& visit) {
  const Cell_tables& t = cell_tables();
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const auto o = cell_origin(cells[i]);
    const unsigned config = cell_configuration(g, o, size);
    for (unsigned p = 0; p < t.patch_count[config]; ++p) visit(i, o, config, p);
  }
}

inline std::size_t vertex_count(const Sign_grid& g, const std::vector<Cell_key>& cells,
                                std::uint32_t size) {
  std::size_t n = 0;
  for (Cell_key k : cells) n += cell_tables().patch_count[cell_configuration(g, cell_origin(k), size)];
  return n;
}

/// Predicted vertex positions (the frames' origins) of the crossed cells: the surface of the
/// sign grid alone.
inline std::vector<Vec3> predicted_positions(const Sign_grid& g,
                                             const std::vector<Cell_key>& cells,
                                             std::uint32_t size) {
  std::vector<Vec3> out;
  const Cell_tables& t = cell_tables();
  for_each_cell_vertex(g, cells, size, [&](std::size_t, const std::array<std::uint32_t, 3>& o,
                                           unsigned config, unsigned p) {
    const Vec3& f = t.frames[config][p].origin;
    out.push_back({{o[0] + size * f[0], o[1] + size * f[1], o[2] + size * f[2]}});
  });
  return out;
}

/// The split of a quad (q0 q1 q2 q3, counter-clockwise) along its shorter diagonal: true for
/// q0-q2.
inline bool shorter_diagonal_02(const std::vector<Vec3>& P, const std::array<std::uint32_t, 4>& q) {
  return squared_distance(P[q[0]], P[q[2]]) <= squared_distance(P[q[1]], P[q[3]]);
}

/// Dual contouring of the crossed cells `cells` (edge `size`) of a sign grid; `positions`
/// holds one point per (cell, patch) in for_each_cell_vertex order. Watertight and manifold
/// as long as every crossed cell of that size is listed. split(points, quad) chooses each
/// quad's diagonal (true: q0-q2), called once per quad in a fixed order. `index` is the
/// Cell_vertices of `cells` (the decoder builds it once and keeps it for the next frame).
template <class Split>
Triangle_soup contour_cells(const Cell_vertices& index, const std::vector<Cell_key>& cells,
                            std::vector<Vec3> positions, Split&& split) {
  const Cell_tables& t = cell_tables();
  Triangle_soup soup;
  soup.points = std::move(positions);
  soup.triangles.reserve(2 * soup.points.size());
  auto vertex_of = [&](const std::array<std::int64_t, 3>& o, unsigned edge) -> std::int64_t {
    std::uint32_t first;
    unsigned config;
    if (!index.find(o, first, config)) return -1;
    const int p = t.patch_of_edge[config][edge];
    return p < 0 ? -1 : std::int64_t(first) + p;
  };
  const std::int64_t s = index.cell_size();
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const auto o = cell_origin(cells[i]);
    const unsigned config = index.cell_configuration_of(i);
    for (unsigned d = 0; d < 3; ++d) {
      // The edge of this cell along axis d from its lowest corner (local edge 4d).
      const bool start_inside = config & 1u;
      if (start_inside == bool((config >> (1u << d)) & 1u)) continue;
      const unsigned a1 = (d + 1) % 3, a2 = (d + 2) % 3;
      // The four cells around the edge, counter-clockwise about +axis d.
      const int quadrant[4][2] = {{-1, -1}, {0, -1}, {0, 0}, {-1, 0}};
      std::array<std::int64_t, 4> v;
      bool complete = true;
      for (int q = 0; q < 4; ++q) {
        std::array<std::int64_t, 3> c{{o[0], o[1], o[2]}};
        c[a1] += quadrant[q][0] * s;
        c[a2] += quadrant[q][1] * s;
        const unsigned edge = 4 * d + unsigned(-quadrant[q][0]) + 2 * unsigned(-quadrant[q][1]);
        v[q] = vertex_of(c, edge);
        complete = complete && v[q] >= 0;
      }
      if (!complete) continue;  // only when the caller's cell list is incomplete
      if (!start_inside) std::swap(v[1], v[3]);  // outward normal along -axis d
      const auto u = [&](int q) { return std::uint32_t(v[q]); };
      if (split(soup.points, std::array<std::uint32_t, 4>{{u(0), u(1), u(2), u(3)}})) {
        soup.triangles.push_back({{u(0), u(1), u(2)}});
        soup.triangles.push_back({{u(0), u(2), u(3)}});
      } else {
        soup.triangles.push_back({{u(0), u(1), u(3)}});
        soup.triangles.push_back({{u(1), u(2), u(3)}});
      }
    }
  }
  return soup;
}

template <class Split>
Triangle_soup contour_cells(const Sign_grid& g, const std::vector<Cell_key>& cells,
                            std::uint32_t size, std::vector<Vec3> positions, Split&& split) {
  return contour_cells(Cell_vertices(g, cells, size), cells, std::move(positions), split);
}

/// Dual contouring with every quad split along its shorter diagonal.
inline Triangle_soup contour_cells(const Sign_grid& g, const std::vector<Cell_key>& cells,
                                   std::uint32_t size, std::vector<Vec3> positions) {
  return contour_cells(g, cells, size, std::move(positions), shorter_diagonal_02);
}

}  // namespace internal
}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
