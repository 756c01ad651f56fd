// SPDX-License-Identifier: LGPL-3.0-or-later
// Machinery of repair_triangle_soup.h: edge keys and counts, face components, and the
// oriented-manifold test of a triangle soup.
#ifndef CGAL_DEFORMABLE_SHAPE_ANALYSIS_IO_INTERNAL_SOUP_TOPOLOGY_H
#define CGAL_DEFORMABLE_SHAPE_ANALYSIS_IO_INTERNAL_SOUP_TOPOLOGY_H

#include <CGAL/Union_find.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace CGAL {
namespace Deformable_shape_analysis {
namespace IO {

namespace internal {

/// The key of the undirected edge {a, b}.
inline std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

/// The undirected edges of a triangle soup: how many, how many with one face (boundary) and with
/// more than two (non-manifold), and the first non-manifold one by vertex indices ({-1, -1}: none).
struct Edge_counts {
  std::size_t edges = 0, boundary = 0, non_manifold = 0;
  std::pair<int, int> first_non_manifold{-1, -1};
};

inline Edge_counts edge_counts(const std::vector<std::array<std::size_t, 3>>& faces) {
  std::vector<std::uint64_t> keys;
  keys.reserve(faces.size() * 3);
  for (const auto& f : faces)
    for (int c = 0; c < 3; ++c) keys.push_back(edge_key(int(f[c]), int(f[(c + 1) % 3])));
  std::sort(keys.begin(), keys.end());
  Edge_counts counts;
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    if (j - i == 1) ++counts.boundary;
    else if (j - i > 2 && counts.non_manifold++ == 0)
      counts.first_non_manifold = {int(keys[i] >> 32), int(keys[i] & 0xffffffffu)};
    ++counts.edges;
    i = j;
  }
  return counts;
}

/// Labels the faces of a triangle soup by connected component (faces sharing a vertex are
/// connected: for a manifold soup the same as sharing edges) and returns the number of components.
inline std::size_t face_components(const std::vector<std::array<std::size_t, 3>>& faces, std::size_t number_of_points,
                                   std::vector<std::size_t>& component_of) {
  using Sets = CGAL::Union_find<std::size_t>;
  Sets sets;
  std::vector<Sets::handle> set_of;
  set_of.reserve(number_of_points);
  for (std::size_t v = 0; v < number_of_points; ++v) set_of.push_back(sets.make_set(v));
  for (const auto& f : faces) {
    sets.unify_sets(set_of[f[0]], set_of[f[1]]);
    sets.unify_sets(set_of[f[0]], set_of[f[2]]);
  }
  std::vector<std::size_t> label(number_of_points, std::size_t(-1));
  std::size_t count = 0;
  component_of.resize(faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    std::size_t& l = label[*sets.find(set_of[faces[f][0]])];
    if (l == std::size_t(-1)) l = count++;
    component_of[f] = l;
  }
  return count;
}

/// Whether a triangle soup is what CGAL's polygon_soup_to_polygon_mesh needs: every directed
/// edge at most once (consistent orientation, at most two faces per edge) and the faces around
/// each vertex one fan. The same answer as PMP::is_polygon_soup_a_polygon_mesh for triangles,
/// hand-written because that one builds ordered sets: 2.9 s on the 330K-face fsaverage white
/// (loaded machine), and replacing it took the repair there from 5.3 s to 1.5 s.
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
}  // namespace Deformable_shape_analysis
}  // namespace CGAL

#endif
