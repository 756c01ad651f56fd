// SPDX-License-Identifier: LGPL-3.0-or-later
// The encoder's analysis of a frame, computed once and shared by its static (I-frame) and
// predicted (P-frame) codings: the sign grid and its octree, the static connectivity streams
// and crossed cells, the exact dual-contouring vertices, the exact surface's normals at them
// (for the closed-loop normal coordinates, internal/Geometry_coder.h) and its quad diagonals.
#ifndef CGAL_ISOSURFACE_COMPRESSION_INTERNAL_FRAME_ANALYSIS_H
#define CGAL_ISOSURFACE_COMPRESSION_INTERNAL_FRAME_ANALYSIS_H

#include <CGAL/Isosurface_compression/Sign_grid.h>
#include <CGAL/Isosurface_compression/Sign_octree.h>
#include <CGAL/Isosurface_compression/dual_contouring.h>
#include <CGAL/Isosurface_compression/internal/Connectivity_coder.h>
#include <CGAL/Isosurface_compression/internal/Geometry_coder.h>

#include <vector>

namespace CGAL {
namespace Isosurface_compression {
namespace internal {

/// What both codings of a frame share: signs, octree, connectivity, the vertex neighbourhoods,
/// the exact vertices, their surface normals (for the closed-loop normal coordinates) and
/// diagonals.
struct Frame_analysis {
  explicit Frame_analysis(const Signed_field& field)
      : signs(field.sign_grid()), tree(signs), cells(encode_connectivity(signs, tree, connectivity)),
        neighbourhoods(signs, cells) {
    exact_positions = qef_positions(field, signs, cells);
    exact_normals = surface_normals(signs, cells, exact_positions);
    exact_diagonals = internal::exact_diagonals(signs, cells, exact_positions);
  }
  Sign_grid signs;
  Sign_octree tree;  // also codes a P-frame's connectivity in the predicted-sign contexts
  Connectivity_streams connectivity;
  std::vector<Cell_key> cells;
  Vertex_neighbourhoods neighbourhoods;
  std::vector<Vec3> exact_positions, exact_normals;
  std::vector<bool> exact_diagonals;
};

}  // namespace internal
}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
