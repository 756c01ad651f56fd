// SPDX-License-Identifier: LGPL-3.0-or-later
// Plain data types of the cortical surface readers and writers: a triangle surface, per-vertex
// labels with their colour/name table, a FreeSurfer label subset, and the I/O error type.
#ifndef CGAL_CORTICAL_SURFACE_MATCHING_IO_CORTICAL_DATA_H
#define CGAL_CORTICAL_SURFACE_MATCHING_IO_CORTICAL_DATA_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace CGAL {
namespace Cortical_surface_matching {
namespace IO {

using Surface_mesh_flows::Face_matrix;
using Surface_mesh_flows::Vertex_matrix;

/// A file that cannot be read or written: missing, truncated, wrong magic, corrupt, or whose
/// content violates a documented precondition (per-vertex data whose count does not match the
/// surface, NaN coordinates, faces out of range). `what()` is "FILE: problem"; `file()` is FILE.
/// Derived from `Invalid_input`, so code catching the library's invalid-input exception catches
/// it too.
class Io_error : public Surface_mesh_flows::Invalid_input {
public:
  Io_error(const std::string& file, const std::string& problem)
      : Invalid_input(file + ": " + problem), file_(file) {}
  const std::string& file() const { return file_; }

private:
  std::string file_;
};

/// A triangle surface: `vertices` n x 3 (mm), `faces` m x 3 vertex indices (0-based), counter-
/// clockwise seen from outside for a correctly oriented closed surface. Row i of `vertices` is
/// vertex i of the file: readers never reorder or merge vertices.
struct Surface {
  Vertex_matrix vertices;
  Face_matrix faces;
  std::size_t number_of_vertices() const { return static_cast<std::size_t>(vertices.rows()); }
  std::size_t number_of_faces() const { return static_cast<std::size_t>(faces.rows()); }
};

/// One row of a label table: the label index used in `Labels::values`, its name and colour
/// (RGBA, 0-255; FreeSurfer's "transparency" t is stored as alpha = 255 - t).
struct Label_entry {
  int index = 0;
  std::string name;
  std::array<std::uint8_t, 4> rgba{{0, 0, 0, 255}};
};

/// Index -> name, colour. Empty when the file has no table (text, CSV, mz3 labels).
struct Label_table {
  std::vector<Label_entry> entries;
  bool empty() const { return entries.empty(); }
  /// The entry with this index, or nullptr.
  const Label_entry* find(int index) const {
    for (const Label_entry& e : entries)
      if (e.index == index) return &e;
    return nullptr;
  }
};

/// Per-vertex labels: `values[i]` is the label index of vertex i; -1 means "no label" (a
/// FreeSurfer annotation value that is not in the colour table, e.g. an unlabelled vertex).
struct Labels {
  std::vector<int> values;
  Label_table table;
};

/// A FreeSurfer .label file: a subset of vertices with their coordinates and a value each.
struct Label_subset {
  std::vector<int> vertices;     ///< vertex indices, in file order
  Vertex_matrix positions;       ///< one row per listed vertex
  std::vector<double> values;    ///< the last column (often a statistic or 0)
  std::string comment;           ///< the first line without its leading '#'
};

/// Options of the per-vertex readers (scalars and labels).
struct Per_vertex_options {
  /// When non-zero, the number of values the file must hold (the surface's vertex count);
  /// a different count is an `Io_error`. Applied after `first_values`.
  std::size_t expected_vertices = 0;
  /// When non-zero, only the first `first_values` values are kept (the file must hold at least
  /// that many): e.g. 10242 on BrainSpace's lh-then-rh CSV files keeps the left hemisphere.
  std::size_t first_values = 0;
};

}  // namespace IO
}  // namespace Cortical_surface_matching
}  // namespace CGAL

#endif
