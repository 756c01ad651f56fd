// SPDX-License-Identifier: LGPL-3.0-or-later
// Machinery of repair_surface.h: edge keys and the oriented-manifold test of a triangle soup.
#ifndef CGAL_CORTICAL_SURFACE_MATCHING_IO_INTERNAL_SOUP_TOPOLOGY_H
#define CGAL_CORTICAL_SURFACE_MATCHING_IO_INTERNAL_SOUP_TOPOLOGY_H

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace CGAL {
namespace Cortical_surface_matching {
namespace IO {

namespace internal {

/// The key of the undirected edge {a, b}.
inline std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

/// Whether a triangle soup is what CGAL's polygon_soup_to_polygon_mesh needs: every directed
/// edge at most once (consistent orientation, at most two faces per edge) and the faces around
/// each vertex one fan. The same answer as PMP::is_polygon_soup_a_polygon_mesh for triangles,
/// hand-written because that one builds ordered sets: 2.9 s on the 330K-face fsaverage white
/// (loaded machine), and replacing it took repair_surface there from 5.3 s to 1.5 s.
inline bool is_oriented_manifold_soup(const std::vector<std::array<std::size_t, 3>>& faces,
                                      std::size_t number_of_points) {
  std::vector<std::uint64_t> directed;
  directed.reserve(faces.size() * 3);
  std::vector<std::size_t> offset(number_of_points + 1, 0);
  for (const auto& f : faces)
    for (int c = 0; c < 3; ++c) {
      if (f[c] == f[(c + 1) % 3]) return false;
      directed.push_back((std::uint64_t(f[c]) << 32) | f[(c + 1) % 3]);
      ++offset[f[c] + 1];
    }
  std::sort(directed.begin(), directed.end());
  if (std::adjacent_find(directed.begin(), directed.end()) != directed.end()) return false;
  for (std::size_t v = 0; v < number_of_points; ++v) offset[v + 1] += offset[v];
  // Around vertex a, face (a, b, o) is the link edge b -> o.
  std::vector<std::pair<std::size_t, std::size_t>> links(offset.back());
  std::vector<std::size_t> fill(offset.begin(), offset.end() - 1);
  for (const auto& f : faces)
    for (int c = 0; c < 3; ++c) links[fill[f[c]]++] = {f[(c + 1) % 3], f[(c + 2) % 3]};
  for (std::size_t v = 0; v < number_of_points; ++v) {
    const auto l = links.begin() + static_cast<std::ptrdiff_t>(offset[v]);
    const std::size_t size = offset[v + 1] - offset[v];
    if (size < 2) continue;
    // Every "from" is unique (unique directed edges), so the link is chains and cycles; a
    // manifold vertex has exactly one of them.
    std::size_t starts = 0;
    for (std::size_t i = 0; i < size; ++i) {
      bool is_target = false;
      for (std::size_t j = 0; j < size; ++j) is_target = is_target || l[j].second == l[i].first;
      starts += !is_target;
    }
    // Walk from a chain start (or anywhere, if all cycles) and count what one walk covers.
    std::size_t at = 0;
    if (starts > 0)
      for (std::size_t k = 0; k < size; ++k) {
        bool is_target = false;
        for (std::size_t j = 0; j < size; ++j) is_target = is_target || l[j].second == l[k].first;
        if (!is_target) { at = k; break; }
      }
    std::size_t covered = 0;
    const std::size_t first = l[at].first;
    for (std::size_t steps = 0; steps <= size; ++steps) {
      ++covered;
      const std::size_t next = l[at].second;
      if (next == first) break;
      std::size_t k = size;
      for (std::size_t j = 0; j < size; ++j)
        if (l[j].first == next) k = j;
      if (k == size) break;
      at = k;
    }
    if (starts > 1 || covered != size) return false;
  }
  return true;
}

}  // namespace internal

}  // namespace IO
}  // namespace Cortical_surface_matching
}  // namespace CGAL

#endif
