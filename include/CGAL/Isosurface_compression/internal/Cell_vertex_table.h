// SPDX-License-Identifier: LGPL-3.0-or-later
// From cells to their dual-contouring vertices in constant time: the lookup shared by the
// contouring (the four cells around a crossed edge), the geometry coder (the 26 neighbouring
// cells), vertex and sign prediction (the cells around a displaced point).
//
// Cell_vertex_table: a top-level array over 8^3-cell tiles, each tile a dense array of 512
// entries allocated when first used, so memory follows the surface (4 bytes per top-level
// tile, 2 KB per tile holding a cell). Cell_vertices: that table for a list of cells of one
// edge, with each vertex's sign configuration; built once per decoded frame and kept as the
// next frame's reference (Vertex_prediction.h).
#ifndef CGAL_ISOSURFACE_COMPRESSION_INTERNAL_CELL_VERTEX_TABLE_H
#define CGAL_ISOSURFACE_COMPRESSION_INTERNAL_CELL_VERTEX_TABLE_H

#include <CGAL/Isosurface_compression/Sign_octree.h>
#include <CGAL/Isosurface_compression/internal/Cell_tables.h>

#include <array>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {
namespace internal {

/// Map from grid cells to (first vertex, vertex count).
class Cell_vertex_table {
public:
  Cell_vertex_table() = default;
  /// For the cells of a grid of 2^exponent cells per axis.
  explicit Cell_vertex_table(int exponent)
      : tiles_per_axis_(((std::uint32_t(1) << exponent) + 7) / 8),
        tile_of_(std::size_t(tiles_per_axis_) * tiles_per_axis_ * tiles_per_axis_, -1) {}

  void insert(const std::array<std::uint32_t, 3>& o, std::uint32_t first, std::uint32_t count) {
    std::int32_t& t = tile_of_[tile_index(o)];
    if (t < 0) {
      t = std::int32_t(tiles_.size());
      tiles_.emplace_back();
      tiles_.back().fill(0);
    }
    tiles_[std::size_t(t)][entry_index(o)] = (first << 3) | count;  // count <= 4
  }

  /// The entry of the cell at `o` (any coordinates): first vertex << 3 | count, 0 if none.
  std::uint32_t entry(const std::array<std::int64_t, 3>& o) const {
    const std::int64_t cells = std::int64_t(tiles_per_axis_) * 8;
    for (std::int64_t c : o)
      if (c < 0 || c >= cells) return 0;
    const std::array<std::uint32_t, 3> u{{std::uint32_t(o[0]), std::uint32_t(o[1]), std::uint32_t(o[2])}};
    const std::int32_t t = tile_of_[tile_index(u)];
    return t < 0 ? 0 : tiles_[std::size_t(t)][entry_index(u)];
  }

  /// Calls visit(vertex) for the vertices of the cell at `o` (any coordinates).
  template <class Visit>
  void for_each_vertex(const std::array<std::int64_t, 3>& o, Visit&& visit) const {
    const std::uint32_t e = entry(o);
    for (std::uint32_t i = 0; i < (e & 7u); ++i) visit((e >> 3) + i);
  }

  /// Calls visit(vertex) for the vertices of the cells lo + {0 .. extent-1}^3, x fastest, then
  /// y, then z (the order of extent^3 for_each_vertex calls), without the cell at
  /// lo + skip (each component in 0 .. extent-1) if skip_cell. Where the cells lie in one
  /// tile, a single tile look-up.
  template <int extent, bool skip_cell = false, class Visit>
  void for_each_vertex_in_box(const std::array<std::int64_t, 3>& lo, Visit&& visit, int skip = 0) const {
    const std::int64_t cells = std::int64_t(tiles_per_axis_) * 8;
    bool one_tile = true;
    for (std::int64_t c : lo) one_tile = one_tile && c >= 0 && c + extent <= cells && (c & 7) + extent <= 8;
    const int skipped = skip_cell ? skip * (1 + extent + extent * extent) : -1;
    if (one_tile) {
      const std::array<std::uint32_t, 3> u{{std::uint32_t(lo[0]), std::uint32_t(lo[1]), std::uint32_t(lo[2])}};
      const std::int32_t t = tile_of_[tile_index(u)];
      if (t < 0) return;
      const std::uint32_t* tile = tiles_[std::size_t(t)].data() + entry_index(u);
      for (int z = 0, i = 0; z < extent; ++z)
        for (int y = 0; y < extent; ++y)
          for (int x = 0; x < extent; ++x, ++i) {
            if (i == skipped) continue;
            const std::uint32_t e = tile[z * 64 + y * 8 + x];
            for (std::uint32_t k = 0; k < (e & 7u); ++k) visit((e >> 3) + k);
          }
      return;
    }
    // Per axis, each coordinate's part of the tile index and of the entry index (-1: off
    // the table).
    std::array<std::array<std::int64_t, extent>, 3> tile, entry;
    const std::int64_t tile_stride[3] = {1, tiles_per_axis_, std::int64_t(tiles_per_axis_) * tiles_per_axis_};
    const std::int64_t entry_stride[3] = {1, 8, 64};
    for (int a = 0; a < 3; ++a)
      for (int d = 0; d < extent; ++d) {
        const std::int64_t c = lo[a] + d;
        tile[a][d] = c < 0 || c >= cells ? -1 : (c >> 3) * tile_stride[a];
        entry[a][d] = (c & 7) * entry_stride[a];
      }
    for (int z = 0, i = 0; z < extent; ++z)
      for (int y = 0; y < extent; ++y)
        for (int x = 0; x < extent; ++x, ++i) {
          if (i == skipped || tile[0][x] < 0 || tile[1][y] < 0 || tile[2][z] < 0) continue;
          const std::int32_t t = tile_of_[std::size_t(tile[0][x] + tile[1][y] + tile[2][z])];
          if (t < 0) continue;
          const std::uint32_t e = tiles_[std::size_t(t)][std::size_t(entry[0][x] + entry[1][y] + entry[2][z])];
          for (std::uint32_t k = 0; k < (e & 7u); ++k) visit((e >> 3) + k);
        }
  }

  /// Calls visit(vertex) for the vertices of the cells o + {-1, 0, 1}^3 (the order of
  /// for_each_vertex_in_box), without the cell o itself unless `with_centre`.
  template <bool with_centre, class Visit>
  void for_each_vertex_around(const std::array<std::int64_t, 3>& o, Visit&& visit) const {
    for_each_vertex_in_box<3, !with_centre>({{o[0] - 1, o[1] - 1, o[2] - 1}}, visit, 1);
  }

private:
  std::size_t tile_index(const std::array<std::uint32_t, 3>& o) const {
    return (std::size_t(o[2] / 8) * tiles_per_axis_ + o[1] / 8) * tiles_per_axis_ + o[0] / 8;
  }
  static std::size_t entry_index(const std::array<std::uint32_t, 3>& o) {
    return (o[2] % 8) * 64 + (o[1] % 8) * 8 + o[0] % 8;
  }
  std::uint32_t tiles_per_axis_ = 0;
  std::vector<std::int32_t> tile_of_;
  std::vector<std::array<std::uint32_t, 512>> tiles_;
};

/// The cells of a list (edge `size`, a power of two) with their vertices in
/// for_each_cell_vertex order: each cell's configuration, each vertex's configuration and
/// patch, and a Cell_vertex_table over the cells' lowest corners divided by `size`.
class Cell_vertices {
public:
  Cell_vertices() = default;
  Cell_vertices(const Sign_grid& g, const std::vector<Cell_key>& cells, std::uint32_t size = 1) : size_(size) {
    while ((std::uint32_t(1) << shift_) < size) ++shift_;
    table_ = Cell_vertex_table(std::max(0, g.exponent() - shift_));
    const Cell_tables& t = cell_tables();
    cell_config_.reserve(cells.size());
    std::uint32_t next = 0;
    for (Cell_key k : cells) {
      const auto o = cell_origin(k);
      const unsigned config = cell_configuration(g, o, size);
      const std::uint32_t count = t.patch_count[config];
      cell_config_.push_back(std::uint8_t(config));
      if (count > 0) table_.insert({{o[0] >> shift_, o[1] >> shift_, o[2] >> shift_}}, next, count);
      for (std::uint32_t p = 0; p < count; ++p) vertex_frame_.push_back(std::uint16_t(4 * config + p));
      next += count;
    }
  }

  std::uint32_t cell_size() const { return size_; }
  std::size_t vertex_count() const { return vertex_frame_.size(); }
  /// The configuration of the i-th cell of the list.
  unsigned cell_configuration_of(std::size_t i) const { return cell_config_[i]; }
  /// The configuration of the cell holding vertex v, and v's patch in it.
  unsigned configuration_of_vertex(std::uint32_t v) const { return vertex_frame_[v] / 4u; }
  unsigned patch_of_vertex(std::uint32_t v) const { return vertex_frame_[v] % 4u; }
  /// The table over cell coordinates divided by cell_size() (for size 1: grid cell origins).
  const Cell_vertex_table& table() const { return table_; }
  /// The first vertex of the listed cell with lowest corner `o` (lattice coordinates, a
  /// multiple of cell_size()) and its configuration; false if the cell is not listed.
  bool find(const std::array<std::int64_t, 3>& o, std::uint32_t& first, unsigned& config) const {
    for (std::int64_t c : o)
      if (c < 0) return false;
    const std::uint32_t e = table_.entry({{o[0] >> shift_, o[1] >> shift_, o[2] >> shift_}});
    if (e == 0) return false;
    first = e >> 3;
    config = configuration_of_vertex(first);
    return true;
  }

private:
  std::uint32_t size_ = 1;
  int shift_ = 0;
  Cell_vertex_table table_;
  std::vector<std::uint8_t> cell_config_;
  std::vector<std::uint16_t> vertex_frame_;  // 4 config + patch
};

}  // namespace internal
}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
