// SPDX-License-Identifier: LGPL-3.0-or-later
// What the encoder reports per frame (in coding order): its type, display index, vertex
// count, the bytes of every section (connectivity, geometry, triangulation flips, P- and
// B-frame parameters and motion), the P- and B-frame's blocks by mode and predicted vertices,
// the bytes of both codings the encoder compared, and the quantization steps.
#ifndef CGAL_ISOSURFACE_COMPRESSION_FRAME_STATISTICS_H
#define CGAL_ISOSURFACE_COMPRESSION_FRAME_STATISTICS_H

#include <CGAL/Isosurface_compression/Stream.h>

#include <cstddef>

namespace CGAL {
namespace Isosurface_compression {

struct Frame_statistics {
  Frame_type type = Frame_type::intra;
  bool reference = true;
  /// The frame's index in the input sequence (B-frames are coded after the next reference).
  std::size_t display_index = 0;
  std::size_t vertices = 0;
  /// geometry_bytes: the static (I-frame) or unpredicted (P-frame) vertex residuals.
  std::size_t point_bytes = 0, leaf_bytes = 0, geometry_bytes = 0, diagonal_bytes = 0;
  /// P-frames: prediction parameters and motion vectors, predicted vertex residuals.
  std::size_t parameter_bytes = 0, motion_bytes = 0, predicted_geometry_bytes = 0;
  /// P- and B-frames: blocks holding vertices, those with a motion vector, predicted vertices.
  std::size_t blocks = 0, predicted_blocks = 0, predicted_vertices = 0;
  /// P- and B-frames: the predicted unit blocks of affine leaves (towards either reference).
  std::size_t affine_blocks = 0;
  /// B-frames: the predicted blocks with a vector to the next reference only and with both,
  /// the vertices predicted from both.
  std::size_t backward_blocks = 0, bidirectional_blocks = 0, bidirectional_vertices = 0;
  /// Section bytes of the two codings the encoder compared (0 where not tried; a B-frame's
  /// place compares static coding with B-frame coding).
  std::size_t intra_bytes = 0, predicted_bytes = 0;
  /// P-frames: the connectivity bytes of the static coding (without predicted-sign contexts).
  std::size_t intra_connectivity_bytes = 0;
  double normal_step = 0, tangential_step = 0;
  std::size_t connectivity_bytes() const { return point_bytes + leaf_bytes; }
  /// Vertex positions and the triangulation flips.
  std::size_t geometry_section_bytes() const { return geometry_bytes + predicted_geometry_bytes + diagonal_bytes; }
  std::size_t motion_section_bytes() const { return parameter_bytes + motion_bytes; }
  std::size_t section_bytes() const {
    return connectivity_bytes() + geometry_section_bytes() + motion_section_bytes();
  }
};

}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
