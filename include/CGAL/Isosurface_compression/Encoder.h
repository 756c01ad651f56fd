// SPDX-License-Identifier: LGPL-3.0-or-later
// The isosurface encoder: a sequence of (volume, isovalue) frames to one stream.
// Coding_mode::frame_by_frame codes every frame statically (Static_encoder.h).
// Coding_mode::motion_prediction (the text's sections 2.3-2.4): after the first frame, each
// frame is also coded as a P-frame predicted from the previous decoded frame
// (internal/Predicted_coding.h), and the encoder keeps whichever of the two codings is
// smaller (so a frame the previous one does not explain costs what static coding costs); an
// I-frame every `gop` frames lets a decoder enter the stream there.
#ifndef CGAL_ISOSURFACE_COMPRESSION_ENCODER_H
#define CGAL_ISOSURFACE_COMPRESSION_ENCODER_H

#include <CGAL/Isosurface_compression/Encoder_options.h>
#include <CGAL/Isosurface_compression/Frame_statistics.h>
#include <CGAL/Isosurface_compression/Reference_surface.h>
#include <CGAL/Isosurface_compression/Sign_grid.h>
#include <CGAL/Isosurface_compression/Static_encoder.h>
#include <CGAL/Isosurface_compression/Stream.h>
#include <CGAL/Isosurface_compression/internal/Predicted_coding.h>

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {

/// One input frame: a volume (not copied; must outlive the call) and its isovalue.
struct Volume_frame {
  const Scalar_grid* volume = nullptr;
  double isovalue = 0;
};

/// The stream and what the encoder reports per frame.
struct Encoded_stream {
  std::vector<std::uint8_t> bytes;
  std::vector<Frame_statistics> frames;
};

/// Codes a sequence of frames (all volumes of the same dimensions) into one stream.
/// `visit(i)` is called after frame i (progress reporting).
template <class Visit>
Encoded_stream encode_isosurfaces(const std::vector<Volume_frame>& frames, Inside inside,
                                  const Encoder_options& options, Visit&& visit) {
  check_options(options);
  if (frames.empty()) throw Invalid_input("no frame to encode");
  const Scalar_grid& first = *frames.front().volume;
  Stream_contents s{stream_header(first, inside), {}};
  Encoded_stream out;
  std::optional<Reference_surface> reference;
  std::map<Cell_key, internal::Block_motion> motion_field;  // the last estimated one, search candidates
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Scalar_grid& v = *frames[i].volume;
    if (v.dims != first.dims)
      throw Invalid_input("frame " + std::to_string(i) + " has other dimensions than frame 0");
    const Signed_field field(v, frames[i].isovalue, inside);
    const internal::Frame_analysis a(field);
    Encoded_frame f = internal::encode_intra(a, frames[i].isovalue, options);
    const bool forced_intra = options.gop > 0 && i % options.gop == 0;
    if (options.mode == Coding_mode::motion_prediction && !forced_intra && reference) {
      internal::Squared_distance_approximant previous(reference->surface());
      Encoded_frame p = internal::encode_predicted(a, frames[i].isovalue, options, *reference, previous, motion_field);
      const std::size_t intra_bytes = f.statistics.section_bytes(), predicted_bytes = p.statistics.section_bytes();
      if (predicted_bytes < intra_bytes) f = std::move(p);
      f.statistics.intra_bytes = intra_bytes;
      f.statistics.predicted_bytes = predicted_bytes;
    }
    if (options.mode == Coding_mode::motion_prediction) reference.emplace(f.signs, f.cells, f.decoded_surface());
    out.frames.push_back(f.statistics);
    s.frames.push_back(std::move(f.record));
    visit(i);
  }
  out.bytes = write_stream(s);
  return out;
}

inline Encoded_stream encode_isosurfaces(const std::vector<Volume_frame>& frames, Inside inside,
                                         const Encoder_options& options = {}) {
  return encode_isosurfaces(frames, inside, options, [](std::size_t) {});
}

}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
