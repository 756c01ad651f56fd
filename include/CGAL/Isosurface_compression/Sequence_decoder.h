// SPDX-License-Identifier: LGPL-3.0-or-later
// Decoding a stream's frames in order: Sequence_decoder keeps each frame's decoded surface
// (a Reference_surface) for the P-frame after it; decode_isosurfaces() decodes a whole stream
// to world-coordinate meshes. Decoding can start at frame 0 or at any I-frame, and
// resynchronizes at the next I-frame after a frame that failed.
#ifndef CGAL_ISOSURFACE_COMPRESSION_SEQUENCE_DECODER_H
#define CGAL_ISOSURFACE_COMPRESSION_SEQUENCE_DECODER_H

#include <CGAL/Isosurface_compression/Decoder.h>
#include <CGAL/Isosurface_compression/Reference_surface.h>
#include <CGAL/Isosurface_compression/Stream.h>
#include <CGAL/Isosurface_compression/dual_contouring.h>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {

/// Decodes the frames of a stream in order, keeping what the next P-frame predicts from.
/// Start it at frame 0 or at any I-frame; after a frame that failed to decode, it refuses
/// P-frames until the next I-frame (where decoding resynchronizes).
class Sequence_decoder {
public:
  explicit Sequence_decoder(const Stream_header& header) : header_(header) {}

  /// The next frame, up to octree level `level` (-1 = all); a P-frame is also decoded in full
  /// for the frames after it.
  Decoded_frame decode(const Frame_record& record, int level = -1) {
    std::optional<Reference_surface> previous;
    if (record.type == Frame_type::predicted) previous.swap(last_);
    last_.reset();  // after a failure, P-frames are refused until the next I-frame
    const Reference_surface* p = previous ? &*previous : nullptr;
    std::optional<internal::Cell_vertices> cells;
    Decoded_frame d = internal::decode_frame(header_, record, -1, p, &cells);
    last_.emplace(d.connectivity.signs, std::move(*cells), d.mesh);
    if (level < 0 || level == header_.exponent) return d;
    return decode_frame(header_, record, level, p);
  }

private:
  Stream_header header_;
  std::optional<Reference_surface> last_;  // the last frame decoded in full, what a P-frame predicts from
};

/// Decodes the frames `first` .. end of a stream to world-coordinate meshes; `first` must be
/// 0 or an I-frame. Errors name the frame.
inline std::vector<Triangle_soup> decode_isosurfaces(const std::vector<std::uint8_t>& bytes,
                                                     int level = -1, std::size_t first = 0) {
  const Stream_contents s = read_stream(bytes.data(), bytes.size());
  Sequence_decoder decoder(s.header);
  std::vector<Triangle_soup> out;
  for (std::size_t i = first; i < s.frames.size(); ++i) {
    try {
      out.push_back(decoder.decode(s.frames[i], level).mesh);
    } catch (const Corrupt_stream& e) {
      throw Corrupt_stream("frame " + std::to_string(i) + ": " + e.what());
    }
    to_world(out.back(), s.header.spacing);
  }
  return out;
}

}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
