// SPDX-License-Identifier: LGPL-3.0-or-later
// Decoding a stream's frames: Sequence_decoder keeps the decoded surfaces (Reference_surface)
// of the last two reference frames for the P- and B-frames after them, and reorders the frames
// to display order (holding back the last reference frame, Stream.h: the frame order);
// decode_isosurfaces() decodes a whole stream to world-coordinate meshes in display order.
// Decoding can start at frame 0 or at any I-frame (the non-reference frames coded right after
// it are displayed before it and skipped), and resynchronizes at the next I-frame after a
// reference frame that failed.
#ifndef CGAL_ISOSURFACE_COMPRESSION_SEQUENCE_DECODER_H
#define CGAL_ISOSURFACE_COMPRESSION_SEQUENCE_DECODER_H

#include <CGAL/Isosurface_compression/Decoder.h>
#include <CGAL/Isosurface_compression/Reference_surface.h>
#include <CGAL/Isosurface_compression/Stream.h>
#include <CGAL/Isosurface_compression/dual_contouring.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {

/// Decodes the frames of a stream in coding order (decode()) or in display order
/// (decode_in_display_order(), then flush()), keeping what the next P- and B-frames predict
/// from. Start it at frame 0 or at any I-frame; after a reference frame that failed to decode,
/// it refuses P- and B-frames until the next I-frame (where decoding resynchronizes; a
/// non-reference frame that failed changes nothing).
class Sequence_decoder {
public:
  explicit Sequence_decoder(const Stream_header& header) : header_(header) {}

  /// The next frame in coding order, up to octree level `level` (-1 = all); a reference frame
  /// is also decoded in full for the frames after it.
  Decoded_frame decode(const Frame_record& record, int level = -1) {
    if (!record.reference)  // a B-frame or a non-reference I-frame (Stream.h)
      return internal::decode_frame(header_, record, level, {{pointer(earlier_), pointer(latest_)}}, nullptr);
    std::optional<Reference_surface> previous;
    previous.swap(latest_);
    earlier_.reset();  // after a failure, P- and B-frames are refused until the next I-frame
    std::optional<internal::Cell_vertices> cells;
    Decoded_frame d = internal::decode_frame(header_, record, -1, {{pointer(previous), nullptr}}, &cells);
    earlier_ = std::move(previous);
    latest_.emplace(d.connectivity.signs, std::move(*cells), d.mesh);
    if (level < 0 || level == header_.exponent) return d;
    return internal::decode_frame(header_, record, level, {{pointer(earlier_), nullptr}}, nullptr);
  }

  /// Decodes the next frame in coding order (as decode()) and returns the frames now due for
  /// display, in display order. The non-reference frames coded right after the first
  /// reference frame this decoder sees are displayed before it (it is an entry point) and are
  /// skipped. Frames already due when decoding throws are returned by the next call.
  std::vector<Decoded_frame> decode_in_display_order(const Frame_record& record, int level = -1) {
    if (record.reference) {
      ++references_;
      if (held_) ready_.push_back(std::move(*held_));
      held_.reset();
    }
    if (!record.reference && references_ < 2) return std::exchange(ready_, {});
    Decoded_frame d = decode(record, level);
    if (record.reference) held_ = std::move(d);
    else ready_.push_back(std::move(d));
    return std::exchange(ready_, {});
  }

  /// The frames still held back at the end of the stream, in display order.
  std::vector<Decoded_frame> flush() {
    if (held_) ready_.push_back(std::move(*held_));
    held_.reset();
    return std::exchange(ready_, {});
  }

private:
  static const Reference_surface* pointer(const std::optional<Reference_surface>& r) { return r ? &*r : nullptr; }

  Stream_header header_;
  // The last two reference frames decoded in full: what P-frames (latest_) and B-frames (both)
  // predict from.
  std::optional<Reference_surface> earlier_, latest_;
  std::size_t references_ = 0;        // reference frames seen
  std::optional<Decoded_frame> held_;  // the last reference frame, displayed after what follows it
  std::vector<Decoded_frame> ready_;   // due for display
};

/// Decodes the frames of a stream from frame `first` (coding order; 0 or an I-frame) on to
/// world-coordinate meshes, in display order: the frames displayed from frame `first` on.
/// Errors name the frame (its display index).
inline std::vector<Triangle_soup> decode_isosurfaces(const std::vector<std::uint8_t>& bytes,
                                                     int level = -1, std::size_t first = 0) {
  const Stream_contents s = read_stream(bytes.data(), bytes.size());
  const std::vector<std::size_t> display = display_indices(s.frames);
  Sequence_decoder decoder(s.header);
  std::vector<Triangle_soup> out;
  auto take = [&](std::vector<Decoded_frame> frames) {
    for (Decoded_frame& d : frames) {
      out.push_back(std::move(d.mesh));
      to_world(out.back(), s.header.spacing);
    }
  };
  for (std::size_t i = first; i < s.frames.size(); ++i) {
    try {
      take(decoder.decode_in_display_order(s.frames[i], level));
    } catch (const Corrupt_stream& e) {
      throw Corrupt_stream("frame " + std::to_string(display[i]) + ": " + e.what());
    }
  }
  take(decoder.flush());
  return out;
}

}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
