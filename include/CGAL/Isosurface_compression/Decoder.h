// SPDX-License-Identifier: LGPL-3.0-or-later
// The isosurface decoder: one frame of a stream, an I-frame (Static_decoder.h), a P-frame
// predicted from the previous decoded reference frame or a B-frame predicted from the previous
// and the next one (internal/Predicted_coding.h), up to any octree level. Their levels coded
// with predicted signs, and their geometry, need those frames; Sequence_decoder.h keeps them
// while decoding a stream.
#ifndef CGAL_ISOSURFACE_COMPRESSION_DECODER_H
#define CGAL_ISOSURFACE_COMPRESSION_DECODER_H

#include <CGAL/Isosurface_compression/Reference_surface.h>
#include <CGAL/Isosurface_compression/Static_decoder.h>
#include <CGAL/Isosurface_compression/Stream.h>
#include <CGAL/Isosurface_compression/internal/Predicted_coding.h>

#include <array>
#include <optional>

namespace CGAL {
namespace Isosurface_compression {

namespace internal {

/// decode_frame(); at full resolution it also hands the frame's Cell_vertices (built once for
/// the geometry's contouring) to `cells` if given, for the next frame's Reference_surface.
inline Decoded_frame decode_frame(const Stream_header& header, const Frame_record& record, int level,
                                  std::array<const Reference_surface*, 2> references,
                                  std::optional<Cell_vertices>* cells) {
  return record.type == Frame_type::intra ? decode_intra(header, record, level, cells)
                                          : decode_predicted(header, record, level, references, cells);
}

}  // namespace internal

/// Decodes frame `record` of a stream with `header`, up to octree level `level` (-1 = all).
/// A P-frame decoded in full needs the previous reference frame's decoded surface,
/// `previous`; a B-frame also the next one's, `next`.
inline Decoded_frame decode_frame(const Stream_header& header, const Frame_record& record, int level = -1,
                                  const Reference_surface* previous = nullptr, const Reference_surface* next = nullptr) {
  return internal::decode_frame(header, record, level, {{previous, next}}, nullptr);
}

}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
