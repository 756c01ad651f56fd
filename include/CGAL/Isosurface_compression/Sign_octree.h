// SPDX-License-Identifier: LGPL-3.0-or-later
// The octree of a sign grid, built bottom-up.
//
// Level l has cells of edge 2^(n-l) lattice units (level 0: the root, level n: grid cells).
// A cell is heterogeneous when the closed box of lattice points it covers is not all of one
// sign. Built bottom-up: level n's heterogeneous cells are the grid cells whose 8 corners
// differ (found with word operations on the rows of the sign grid), and a cell of level l is
// heterogeneous iff one of its 8 children is (if all children are homogeneous they share
// their corners, so they all have one sign and are merged). Every other cell is a homogeneous
// leaf or inside one. Memory and time: O(number of heterogeneous cells) plus one pass over the
// rows of the grid.
#ifndef CGAL_ISOSURFACE_COMPRESSION_SIGN_OCTREE_H
#define CGAL_ISOSURFACE_COMPRESSION_SIGN_OCTREE_H

#include <CGAL/Isosurface_compression/Sign_grid.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {

/// A cell's lowest corner in lattice coordinates, packed as z<<42 | y<<21 | x
/// (so that sorting keys sorts cells by z, then y, then x).
using Cell_key = std::uint64_t;

inline Cell_key cell_key(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  return (Cell_key(z) << 42) | (Cell_key(y) << 21) | Cell_key(x);
}
inline std::array<std::uint32_t, 3> cell_origin(Cell_key k) {
  const Cell_key m = (Cell_key(1) << 21) - 1;
  return {{std::uint32_t(k & m), std::uint32_t((k >> 21) & m), std::uint32_t(k >> 42)}};
}

/// The 8-bit sign configuration of the cell at `origin` with edge `size`: bit c is the sign of
/// corner origin + size * (c&1, (c>>1)&1, (c>>2)&1).
inline unsigned cell_configuration(const Sign_grid& g, std::array<std::uint32_t, 3> o,
                                   std::uint32_t size) {
  unsigned c = 0;
  for (unsigned i = 0; i < 8; ++i)
    if (g.get(o[0] + (i & 1) * size, o[1] + ((i >> 1) & 1) * size, o[2] + ((i >> 2) & 1) * size))
      c |= 1u << i;
  return c;
}

/// The grid cells (edge 1) whose corners differ, sorted by key.
inline std::vector<Cell_key> heterogeneous_grid_cells(const Sign_grid& g) {
  std::vector<Cell_key> cells;
  const std::uint32_t n = g.size(), words = g.words_per_row();
  std::vector<std::uint64_t> any(words), all(words);
  for (std::uint32_t z = 0; z + 1 < n; ++z)
    for (std::uint32_t y = 0; y + 1 < n; ++y) {
      const std::uint64_t* r[4] = {g.row_words(y, z), g.row_words(y + 1, z),
                                   g.row_words(y, z + 1), g.row_words(y + 1, z + 1)};
      for (std::uint32_t w = 0; w < words; ++w) {
        any[w] = r[0][w] | r[1][w] | r[2][w] | r[3][w];
        all[w] = r[0][w] & r[1][w] & r[2][w] & r[3][w];
      }
      for (std::uint32_t w = 0; w < words; ++w) {
        // Bit x of the shifted words holds column x+1.
        const std::uint64_t next_any = (any[w] >> 1) | (w + 1 < words ? any[w + 1] << 63 : 0);
        const std::uint64_t next_all = (all[w] >> 1) | (w + 1 < words ? all[w + 1] << 63 : 0);
        std::uint64_t het = (any[w] | next_any) & ~(all[w] & next_all);
        while (het) {
          const std::uint32_t x = w * 64 + std::uint32_t(__builtin_ctzll(het));
          het &= het - 1;
          if (x + 1 < n) cells.push_back(cell_key(x, y, z));
        }
      }
    }
  return cells;  // generated in (z, y, x) order: already sorted
}

/// The heterogeneous cells of every level of a sign grid's octree.
class Sign_octree {
public:
  explicit Sign_octree(const Sign_grid& g) : depth_(g.exponent()), levels_(g.exponent() + 1) {
    levels_[depth_] = heterogeneous_grid_cells(g);
    for (int l = depth_ - 1; l >= 0; --l) {
      const std::uint32_t mask = ~((std::uint32_t(1) << (depth_ - l)) - 1);
      std::vector<Cell_key>& parents = levels_[l];
      parents.reserve(levels_[l + 1].size() / 2);
      for (Cell_key k : levels_[l + 1]) {
        const auto o = cell_origin(k);
        parents.push_back(cell_key(o[0] & mask, o[1] & mask, o[2] & mask));
      }
      std::sort(parents.begin(), parents.end());
      parents.erase(std::unique(parents.begin(), parents.end()), parents.end());
    }
  }

  /// n: the grid has 2^n + 1 points per axis.
  int depth() const { return depth_; }
  /// Edge length in lattice units of the cells of `level`.
  std::uint32_t cell_size(int level) const { return std::uint32_t(1) << (depth_ - level); }
  /// The heterogeneous cells of `level` (0 = root .. depth() = grid cells), sorted by key.
  const std::vector<Cell_key>& heterogeneous_cells(int level) const { return levels_[level]; }
  bool is_heterogeneous(int level, Cell_key k) const {
    return std::binary_search(levels_[level].begin(), levels_[level].end(), k);
  }

private:
  int depth_;
  std::vector<std::vector<Cell_key>> levels_;
};

}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
