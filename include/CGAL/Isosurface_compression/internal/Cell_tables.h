// SPDX-License-Identifier: LGPL-3.0-or-later
// Per-configuration tables of a cell, computed once from the 8-bit sign configuration.
//
// Corner c sits at (c&1, (c>>1)&1, (c>>2)&1). Edge e = 4d + u + 2v runs along axis d from the
// corner with coordinate u on axis (d+1)%3 and v on axis (d+2)%3. The crossed edges of a cell
// are grouped into surface patches: on each face the two crossings are joined; on a face with
// four crossings (an ambiguous face) the inside corners are cut off, i.e. inside is
// 6-connected. The rule depends only on the face, so neighbouring cells agree and the
// patches are the cycles of a closed manifold surface; dual contouring puts one vertex per
// patch (one per heterogeneous cell except in ambiguous cells). Each patch also gets a local
// frame: the predicted position (mean of its edge midpoints), the normal axis (the mean
// inside-to-outside edge direction) and two tangent axes; the geometry coder averages the
// normals over neighbouring cells (Geometry_coder.h, vertex_normals()).
#ifndef CGAL_ISOSURFACE_COMPRESSION_INTERNAL_CELL_TABLES_H
#define CGAL_ISOSURFACE_COMPRESSION_INTERNAL_CELL_TABLES_H

#include <array>
#include <cmath>
#include <cstdint>

namespace CGAL {
namespace Isosurface_compression {
namespace internal {

using Vec3 = std::array<double, 3>;

/// std::llround(x) for |x| < 2^52 (round half away from zero), without the library call:
/// x - trunc(x) is exact there.
inline std::int64_t round_to_integer(double x) {
  const double t = double(std::int64_t(x));
  const double f = x - t;
  return std::int64_t(t) + (f >= 0.5) - (f <= -0.5);
}

inline std::array<unsigned, 2> edge_corners(unsigned e) {
  const unsigned d = e / 4, u = e & 1, v = (e >> 1) & 1;
  const unsigned a1 = (d + 1) % 3, a2 = (d + 2) % 3;
  const unsigned start = (u << a1) | (v << a2);
  return {{start, start | (1u << d)}};
}

struct Patch_frame {
  Vec3 origin, normal, tangent1, tangent2;
};

/// Sets the tangent axes of a frame from its unit normal: tangent1 = normal x (the axis
/// least aligned with the normal), normalized; tangent2 = normal x tangent1.
inline void set_tangents(Patch_frame& f) {
  auto cross = [](const Vec3& a, const Vec3& b) {
    return Vec3{{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
  };
  unsigned least = 0;
  for (unsigned a = 1; a < 3; ++a)
    if (std::abs(f.normal[a]) < std::abs(f.normal[least])) least = a;
  Vec3 axis{{0, 0, 0}};
  axis[least] = 1;
  const Vec3 t = cross(f.normal, axis);
  const double l = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
  f.tangent1 = {{t[0] / l, t[1] / l, t[2] / l}};
  f.tangent2 = cross(f.normal, f.tangent1);
}

struct Cell_tables {
  // patch_of_edge[config][edge]: the patch of a crossed edge, -1 if the edge is not crossed.
  std::array<std::array<std::int8_t, 12>, 256> patch_of_edge;
  std::array<std::uint8_t, 256> patch_count;
  std::array<std::array<Patch_frame, 4>, 256> frames;

  Cell_tables() {
    for (unsigned config = 0; config < 256; ++config) build(config);
  }

private:
  static bool inside(unsigned config, unsigned corner) { return (config >> corner) & 1u; }

  void build(unsigned config) {
    std::array<unsigned, 12> parent;
    for (unsigned e = 0; e < 12; ++e) parent[e] = e;
    auto find = [&](unsigned e) {
      while (parent[e] != e) e = parent[e] = parent[parent[e]];
      return e;
    };
    auto crossed = [&](unsigned e) {
      const auto c = edge_corners(e);
      return inside(config, c[0]) != inside(config, c[1]);
    };
    for (unsigned d = 0; d < 3; ++d)
      for (unsigned side = 0; side < 2; ++side) {
        unsigned face_edges[4], count = 0;
        for (unsigned e = 0; e < 12; ++e) {
          const auto c = edge_corners(e);
          if (((c[0] >> d) & 1u) == side && ((c[1] >> d) & 1u) == side && crossed(e))
            face_edges[count++] = e;
        }
        if (count == 2) {
          parent[find(face_edges[0])] = find(face_edges[1]);
        } else if (count == 4) {  // cut off each inside corner of the face
          for (unsigned i = 0; i < 4; ++i)
            for (unsigned j = i + 1; j < 4; ++j) {
              const auto a = edge_corners(face_edges[i]), b = edge_corners(face_edges[j]);
              for (unsigned ca : a)
                if (inside(config, ca) && (ca == b[0] || ca == b[1]))
                  parent[find(face_edges[i])] = find(face_edges[j]);
            }
        }
      }
    std::array<int, 12> id_of_root;
    id_of_root.fill(-1);
    unsigned patches = 0;
    std::array<Vec3, 4> sum_mid{}, sum_dir{};
    std::array<int, 4> edges_in{};
    for (unsigned e = 0; e < 12; ++e) {
      patch_of_edge[config][e] = -1;
      if (!crossed(e)) continue;
      const unsigned r = find(e);
      if (id_of_root[r] < 0) id_of_root[r] = int(patches++);
      const int p = id_of_root[r];
      patch_of_edge[config][e] = std::int8_t(p);
      const auto c = edge_corners(e);
      const unsigned d = e / 4;
      for (unsigned a = 0; a < 3; ++a) sum_mid[p][a] += a == d ? 0.5 : double((c[0] >> a) & 1u);
      sum_dir[p][d] += inside(config, c[0]) ? 1.0 : -1.0;  // from inside towards outside
      ++edges_in[p];
    }
    patch_count[config] = std::uint8_t(patches);
    for (unsigned p = 0; p < patches; ++p) {
      Patch_frame& f = frames[config][p];
      for (unsigned a = 0; a < 3; ++a) f.origin[a] = sum_mid[p][a] / edges_in[p];
      double len = std::sqrt(sum_dir[p][0] * sum_dir[p][0] + sum_dir[p][1] * sum_dir[p][1] +
                             sum_dir[p][2] * sum_dir[p][2]);
      f.normal = len > 0 ? Vec3{{sum_dir[p][0] / len, sum_dir[p][1] / len, sum_dir[p][2] / len}}
                         : Vec3{{1, 0, 0}};
      set_tangents(f);
    }
  }
};

inline const Cell_tables& cell_tables() {
  static const Cell_tables tables;
  return tables;
}

}  // namespace internal
}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
