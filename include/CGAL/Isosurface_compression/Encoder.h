// SPDX-License-Identifier: LGPL-3.0-or-later
// The isosurface encoder: a sequence of (volume, isovalue) frames to one stream.
// Coding_mode::frame_by_frame codes every frame statically (Static_encoder.h).
// Coding_mode::motion_prediction (the text's sections 2.3-2.4): after the first frame, each
// reference frame is also coded as a P-frame predicted from the previous decoded reference
// frame, and each other frame as a B-frame predicted from the decoded reference frames before
// and after it (internal/Predicted_coding.h); the encoder keeps whichever of that and static
// coding is smaller (so a frame the references do not explain costs what static coding
// costs). Frame order: every (b_frames + 1)-th frame, the last and each forced I-frame (an
// I-frame every `gop` frames, where a decoder can enter the stream) are reference frames;
// each is coded before the frames displayed between it and the reference frame before
// (Stream.h), so those are predicted from both. With affine motion (Motion_options), each
// P- and B-frame is coded with and without affine leaves and the smaller coding kept.
#ifndef CGAL_ISOSURFACE_COMPRESSION_ENCODER_H
#define CGAL_ISOSURFACE_COMPRESSION_ENCODER_H

#include <CGAL/Isosurface_compression/Encoder_options.h>
#include <CGAL/Isosurface_compression/Frame_statistics.h>
#include <CGAL/Isosurface_compression/Reference_surface.h>
#include <CGAL/Isosurface_compression/Sign_grid.h>
#include <CGAL/Isosurface_compression/Static_encoder.h>
#include <CGAL/Isosurface_compression/Stream.h>
#include <CGAL/Isosurface_compression/internal/Predicted_coding.h>

#include <array>
#include <map>
#include <memory>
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

/// Whether frame i (display order) of `count` is a reference frame under `options`.
inline bool is_reference_frame(std::size_t i, std::size_t count, const Encoder_options& options) {
  if (options.mode != Coding_mode::motion_prediction) return true;
  const bool forced_intra = options.gop > 0 && i % options.gop == 0;
  return forced_intra || i % (options.b_frames + 1) == 0 || i + 1 == count;
}

/// The display indices of `count` frames in coding order: each reference frame, then the
/// frames displayed between the reference frame before and it.
inline std::vector<std::size_t> coding_order(std::size_t count, const Encoder_options& options) {
  std::vector<std::size_t> order;
  std::size_t previous = 0;
  for (std::size_t i = 0; i < count; ++i) {
    if (!is_reference_frame(i, count, options)) continue;
    order.push_back(i);
    for (std::size_t b = i > 0 ? previous + 1 : i; b < i; ++b) order.push_back(b);
    previous = i;
  }
  return order;
}

/// Codes a sequence of frames (all volumes of the same dimensions) into one stream.
/// `visit(i)` is called after frame i (display index; progress reporting), in coding order.
template <class Visit>
Encoded_stream encode_isosurfaces(const std::vector<Volume_frame>& frames, Inside inside,
                                  const Encoder_options& options, Visit&& visit) {
  check_options(options);
  if (frames.empty()) throw Invalid_input("no frame to encode");
  const Scalar_grid& first = *frames.front().volume;
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (frames[i].volume->dims != first.dims)
      throw Invalid_input("frame " + std::to_string(i) + " has other dimensions than frame 0");
  Stream_contents s{stream_header(first, inside), {}};
  Encoded_stream out;
  // A decoded reference frame and the squared distance to it (not moved: the distance's
  // search tree points into it).
  struct Reference {
    Reference_surface surface;
    internal::Squared_distance_approximant distance;
    std::size_t display_index;
    Reference(const Encoded_frame& f, std::size_t i)
        : surface(f.signs, f.cells, f.decoded_surface()), distance(surface.surface()), display_index(i) {}
  };
  std::unique_ptr<Reference> earlier, latest;  // the two last reference frames coded
  std::map<Cell_key, internal::Block_motion> motion_field;  // the last P-frame's, search candidates
  const bool predictive = options.mode == Coding_mode::motion_prediction;
  for (std::size_t i : coding_order(frames.size(), options)) {
    const Signed_field field(*frames[i].volume, frames[i].isovalue, inside);
    const internal::Frame_analysis a(field);
    Encoded_frame f = internal::encode_intra(a, frames[i].isovalue, options);
    const bool reference = is_reference_frame(i, frames.size(), options);
    const bool forced_intra = options.gop > 0 && i % options.gop == 0;
    // With affine leaves allowed, a P- or B-frame is also coded with translations only and
    // the smaller coding kept: the rate model prices an affine leaf by its vertices' distances
    // to the references, which do not see how well the map matches the surface along it.
    auto encode_predicted = [&](std::array<const Reference_surface*, 2> references,
                                const std::vector<internal::Motion_reference>& motion_references,
                                std::map<Cell_key, internal::Block_motion>* estimated_field) {
      Encoded_frame best =
          internal::encode_predicted(a, frames[i].isovalue, options, references, motion_references, estimated_field);
      if (!options.motion.affine_motion) return best;
      Encoder_options translations = options;
      translations.motion.affine_motion = false;
      std::map<Cell_key, internal::Block_motion> translation_field;
      Encoded_frame t = internal::encode_predicted(a, frames[i].isovalue, translations, references, motion_references,
                                                   estimated_field ? &translation_field : nullptr);
      if (t.statistics.section_bytes() > best.statistics.section_bytes()) return best;
      if (estimated_field) *estimated_field = std::move(translation_field);
      return t;
    };
    std::optional<Encoded_frame> p;
    if (predictive && reference && !forced_intra && latest) {
      std::map<Cell_key, internal::Block_motion> field;
      p = encode_predicted({{&latest->surface, nullptr}},
                           {internal::Motion_reference{&latest->distance, &motion_field, 1}}, &field);
      motion_field = std::move(field);
    } else if (!reference) {
      // The B-frame's share of the distance between its references scales the P-frame's field.
      const double share = double(i - earlier->display_index) / double(latest->display_index - earlier->display_index);
      p = encode_predicted({{&earlier->surface, &latest->surface}},
                           {internal::Motion_reference{&earlier->distance, &motion_field, share},
                            internal::Motion_reference{&latest->distance, &motion_field, share - 1}},
                           nullptr);
    }
    if (p) {
      const std::size_t intra_bytes = f.statistics.section_bytes(), predicted_bytes = p->statistics.section_bytes();
      if (predicted_bytes < intra_bytes) f = std::move(*p);
      f.statistics.intra_bytes = intra_bytes;
      f.statistics.predicted_bytes = predicted_bytes;
    }
    f.record.reference = f.statistics.reference = reference;
    f.statistics.display_index = i;
    if (predictive && reference) {
      earlier = std::move(latest);
      latest = std::make_unique<Reference>(f, i);
    }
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
