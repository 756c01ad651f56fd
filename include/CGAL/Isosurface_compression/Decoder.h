// SPDX-License-Identifier: LGPL-3.0-or-later
// The isosurface decoder: one frame of a stream, an I-frame (Static_decoder.h) or a P-frame
// predicted from its previous decoded frame (internal/Predicted_coding.h), up to any octree
// level. A P-frame's levels coded with predicted signs, and its geometry, need the previous
// frame; Sequence_decoder.h keeps it while decoding a stream in order.
#ifndef CGAL_ISOSURFACE_COMPRESSION_DECODER_H
#define CGAL_ISOSURFACE_COMPRESSION_DECODER_H

#include <CGAL/Isosurface_compression/Reference_surface.h>
#include <CGAL/Isosurface_compression/Static_decoder.h>
#include <CGAL/Isosurface_compression/Stream.h>
#include <CGAL/Isosurface_compression/internal/Predicted_coding.h>

#include <optional>

namespace CGAL {
namespace Isosurface_compression {

namespace internal {

/// decode_frame(); at full resolution it also hands the frame's Cell_vertices (built once for
/// the geometry's contouring) to `cells` if given, for the next frame's Reference_surface.
inline Decoded_frame decode_frame(const Stream_header& header, const Frame_record& record, int level,
                                  const Reference_surface* previous, std::optional<Cell_vertices>* cells) {
  return record.type == Frame_type::predicted ? decode_predicted(header, record, level, previous, cells)
                                              : decode_intra(header, record, level, cells);
}

}  // namespace internal

/// Decodes frame `record` of a stream with `header`, up to octree level `level` (-1 = all).
/// A P-frame decoded in full needs the previous frame's decoded surface, `previous`.
inline Decoded_frame decode_frame(const Stream_header& header, const Frame_record& record,
                                  int level = -1, const Reference_surface* previous = nullptr) {
  return internal::decode_frame(header, record, level, previous, nullptr);
}

}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
