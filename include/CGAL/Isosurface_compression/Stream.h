// SPDX-License-Identifier: LGPL-3.0-or-later
// The stream container of the isosurface codec (all integers little-endian).
//
//   header   "ISOC"  u16 version (8)  u8 grid exponent n  u8 inside (0 above, 1 below)
//            u32 nx, ny, nz (volume samples)  f64 spacing x, y, z  u32 frame count
//   frame    u8 type (0 = I-frame: coded statically, 1 = P-frame: predicted from the
//            previous reference frame, 2 = B-frame: predicted from the two last reference
//            frames; bit 7 set: not a reference frame)  f64 isovalue  f64 normal step
//            f64 tangential step  u32 vertex count
//            u8 section count, then per section u32 length, then the sections' bytes
//            (I-frame: connectivity points, leaf bits, geometry, triangulation flips;
//             P- and B-frame: connectivity points, leaf bits, prediction parameters, motion
//             vectors, predicted geometry, unpredicted geometry, triangulation flips)
//   trailer  u32 CRC-32 (zlib) of every byte before it
//   P- and B-frame prediction parameters (internal::Prediction_parameters writes and reads
//            them): u8 connectivity coding  u8 vertex prediction  u8 unit block size
//            u8 macroblock size  f64 motion step  f64 ellipsoid radii normal, tangential
//            4 x i8 Lloyd offsets (internal/Lloyd_quantizer.h)
// A frame type names its sections, so frame types are added without changing the layout.
// Version 2 added P-frames and codes the tangential residual components before the normal
// one. Version 3 codes the residuals in frames whose normal is averaged over the
// neighbouring cells, with the normal component's contexts from decoded neighbours, and adds
// the P-frame's connectivity coding (u8, first in its prediction parameters: 1 = in the
// contexts of the motion-compensated predicted signs, decoded after its motion vectors;
// 0 = static). Version 4 adds the P-frame's vertex prediction (u8, second in its prediction
// parameters: 1 = tangential and normal components, 0 = normal only). Version 5 codes the
// motion of variable-size blocks: the prediction parameters' block size is the smallest
// block, followed by the macroblock size (u8), and the motion section holds each
// macroblock's octree split flags (internal/Motion_coder.h).
// Version 6 adds B-frames and the frame order (without B-frames a stream is the version-5
// stream but for its version field). Frames are stored in coding order. Reference frames
// (I and P) are displayed in coding order; the non-reference frames coded after a reference
// frame R are displayed, in coding order, between the reference frame before R and R (so a
// decoder holds back one frame, R, until the next reference frame, and the stream needs no
// display index). A B-frame is a non-reference frame predicted from both (its motion section
// holds a vector per reference and block, internal/Motion_coder.h); a non-reference I-frame
// is a B-frame's place coded statically. P-frames must be reference frames, B-frames must
// not, and a non-reference frame needs two reference frames before it.
// Version 7 codes the predicted vertices' tangential residuals in context sets of their own
// (internal/Geometry_coder.h) and a P-frame's affine leaves (in its motion section, per leaf of
// two unit blocks or more with a vector an affine bit and, if set, the matrix's nine entries:
// internal/Motion_coder.h); the layout is version 6's.
// Version 8 gives B-frames affine leaves too (per leaf of two unit blocks or more and per
// reference it has a vector for, an affine bit and, if set, the matrix's nine entries);
// P-frames are coded as in version 7.
// Streams of other versions are refused with a message naming both versions. Every read is
// bounds-checked; sizes are validated before any allocation that depends on them.
#ifndef CGAL_ISOSURFACE_COMPRESSION_STREAM_H
#define CGAL_ISOSURFACE_COMPRESSION_STREAM_H

#include <CGAL/Isosurface_compression/Encoder_options.h>
#include <CGAL/Isosurface_compression/Errors.h>
#include <CGAL/Isosurface_compression/Sign_grid.h>
#include <CGAL/Isosurface_compression/internal/Lloyd_quantizer.h>

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {

constexpr std::uint16_t stream_version = 8;

enum class Frame_type : std::uint8_t { intra = 0, predicted = 1, bidirectional = 2 };

struct Stream_header {
  int exponent = 1;
  Inside inside = Inside::above;
  std::array<std::uint32_t, 3> dims{{0, 0, 0}};
  std::array<double, 3> spacing{{1, 1, 1}};
};

struct Frame_record {
  Frame_type type = Frame_type::intra;
  /// A reference frame is what later P- and B-frames predict from (Stream.h: the frame order).
  bool reference = true;
  double isovalue = 0;
  double normal_step = 0, tangential_step = 0;
  std::uint32_t vertex_count = 0;
  std::vector<std::vector<std::uint8_t>> sections;
};

struct Stream_contents {
  Stream_header header;
  std::vector<Frame_record> frames;
};

/// The header of a stream of frames of volumes with the dimensions and spacing of `volume`.
inline Stream_header stream_header(const Scalar_grid& volume, Inside inside) {
  Stream_header h;
  h.exponent = grid_exponent_for(volume.dims);
  h.inside = inside;
  for (int k = 0; k < 3; ++k) h.dims[k] = std::uint32_t(volume.dims[k]);
  h.spacing = volume.spacing;
  return h;
}

namespace internal {

class Byte_writer {
public:
  template <class T>
  void put(T v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));  // the supported targets are little-endian
    bytes.insert(bytes.end(), b, b + sizeof(T));
  }
  std::vector<std::uint8_t> bytes;
};

class Byte_reader {
public:
  Byte_reader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  template <class T>
  T get(const char* what) {
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, data_ + position_, sizeof(T));
    position_ += sizeof(T);
    return v;
  }
  std::vector<std::uint8_t> bytes(std::size_t n, const char* what) {
    need(n, what);
    std::vector<std::uint8_t> out(data_ + position_, data_ + position_ + n);
    position_ += n;
    return out;
  }
  std::size_t remaining() const { return size_ - position_; }

private:
  void need(std::size_t n, const char* what) {
    if (n > size_ - position_)
      throw Corrupt_stream(std::string("stream truncated while reading ") + what);
  }
  const std::uint8_t* data_;
  std::size_t size_, position_ = 0;
};

inline std::uint32_t crc32_of(const std::uint8_t* data, std::size_t size) {
  uLong crc = crc32(0L, Z_NULL, 0);
  while (size > 0) {  // zlib takes uInt lengths
    const uInt chunk = uInt(std::min<std::size_t>(size, 1u << 30));
    crc = crc32(crc, data, chunk);
    data += chunk;
    size -= chunk;
  }
  return std::uint32_t(crc);
}

inline std::size_t section_count_of(Frame_type t) { return t == Frame_type::intra ? 4 : 7; }

constexpr std::uint8_t non_reference_bit = 0x80;  // of the frame type byte

}  // namespace internal

/// The bytes of a stream.
inline std::vector<std::uint8_t> write_stream(const Stream_contents& s) {
  internal::Byte_writer w;
  for (char c : std::string("ISOC")) w.put(std::uint8_t(c));
  w.put(stream_version);
  w.put(std::uint8_t(s.header.exponent));
  w.put(std::uint8_t(s.header.inside));
  for (auto d : s.header.dims) w.put(d);
  for (auto d : s.header.spacing) w.put(d);
  w.put(std::uint32_t(s.frames.size()));
  for (const Frame_record& f : s.frames) {
    w.put(std::uint8_t(std::uint8_t(f.type) | (f.reference ? 0 : internal::non_reference_bit)));
    w.put(f.isovalue);
    w.put(f.normal_step);
    w.put(f.tangential_step);
    w.put(f.vertex_count);
    w.put(std::uint8_t(f.sections.size()));
    for (const auto& sec : f.sections) w.put(std::uint32_t(sec.size()));
    for (const auto& sec : f.sections) w.bytes.insert(w.bytes.end(), sec.begin(), sec.end());
  }
  w.put(internal::crc32_of(w.bytes.data(), w.bytes.size()));
  return std::move(w.bytes);
}

/// Parses and validates a stream (magic, version, checksum, sizes); throws Corrupt_stream.
inline Stream_contents read_stream(const std::uint8_t* data, std::size_t size) {
  if (size < 8) throw Corrupt_stream("stream too short to hold a header (" +
                                     std::to_string(size) + " bytes)");
  if (std::memcmp(data, "ISOC", 4) != 0) throw Corrupt_stream("not an isosurface stream (wrong magic)");
  std::uint32_t stored;
  std::memcpy(&stored, data + size - 4, 4);
  internal::Byte_reader r(data + 4, size - 8);
  const auto version = r.get<std::uint16_t>("the version");
  if (version != stream_version)
    throw Corrupt_stream("unsupported stream version " + std::to_string(version) + " (this decoder reads version " +
                         std::to_string(stream_version) + "; re-encode the volumes)");
  if (internal::crc32_of(data, size - 4) != stored)
    throw Corrupt_stream("checksum mismatch: the stream is corrupted or truncated");
  Stream_contents s;
  s.header.exponent = r.get<std::uint8_t>("the grid exponent");
  if (s.header.exponent < 1 || s.header.exponent > max_grid_exponent)
    throw Corrupt_stream("grid exponent " + std::to_string(s.header.exponent) + " out of range");
  const auto inside = r.get<std::uint8_t>("the inside flag");
  if (inside > 1) throw Corrupt_stream("bad inside flag");
  s.header.inside = Inside(inside);
  for (auto& d : s.header.dims) {
    d = r.get<std::uint32_t>("the dimensions");
    if (d == 0 || std::uint64_t(d) + 2 > (std::uint64_t(1) << s.header.exponent) + 1)
      throw Corrupt_stream("volume dimensions do not fit the grid exponent");
  }
  for (auto& d : s.header.spacing) {
    d = r.get<double>("the spacing");
    if (!std::isfinite(d) || d <= 0) throw Corrupt_stream("bad voxel spacing");
  }
  const auto frames = r.get<std::uint32_t>("the frame count");
  constexpr std::size_t min_frame_bytes = 1 + 8 * 3 + 4 + 1;
  if (frames > r.remaining() / min_frame_bytes) throw Corrupt_stream("absurd frame count");
  s.frames.resize(frames);
  std::size_t references = 0;
  for (Frame_record& f : s.frames) {
    const auto type_byte = r.get<std::uint8_t>("a frame type");
    const auto type = std::uint8_t(type_byte & ~internal::non_reference_bit);
    if (type > std::uint8_t(Frame_type::bidirectional))
      throw Corrupt_stream("unknown frame type " + std::to_string(type));
    f.type = Frame_type(type);
    f.reference = (type_byte & internal::non_reference_bit) == 0;
    if (f.reference != (f.type != Frame_type::bidirectional) && f.type != Frame_type::intra)
      throw Corrupt_stream(f.reference ? "a B-frame marked as a reference frame"
                                       : "a P-frame marked as a non-reference frame");
    references += f.reference;
    if (!f.reference && references < 2)
      throw Corrupt_stream("a non-reference frame before the second reference frame");
    f.isovalue = r.get<double>("an isovalue");
    f.normal_step = r.get<double>("a quantization step");
    f.tangential_step = r.get<double>("a quantization step");
    if (!std::isfinite(f.isovalue) || !(f.normal_step >= min_quantization_step) ||
        !(f.tangential_step >= min_quantization_step) || f.normal_step > 1 ||
        f.tangential_step > 1)
      throw Corrupt_stream("bad isovalue or quantization step");
    f.vertex_count = r.get<std::uint32_t>("a vertex count");
    const auto sections = r.get<std::uint8_t>("a section count");
    if (sections != internal::section_count_of(f.type))
      throw Corrupt_stream("wrong section count for the frame type");
    std::vector<std::uint32_t> lengths(sections);
    for (auto& l : lengths) l = r.get<std::uint32_t>("a section length");
    for (auto l : lengths) f.sections.push_back(r.bytes(l, "a section"));
  }
  if (r.remaining() != 0) throw Corrupt_stream("trailing bytes after the last frame");
  return s;
}

/// The display index of each frame of `frames` (coding order; Stream.h: the frame order).
inline std::vector<std::size_t> display_indices(const std::vector<Frame_record>& frames) {
  std::vector<std::size_t> out(frames.size());
  std::size_t next = 0, held = frames.size();  // the reference frame not displayed yet
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (!frames[i].reference) {
      out[i] = next++;
      continue;
    }
    if (held < frames.size()) out[held] = next++;
    held = i;
  }
  if (held < frames.size()) out[held] = next;
  return out;
}

namespace internal {

/// The parameters a P- or B-frame's decoder needs besides the steps (its third section).
struct Prediction_parameters {
  bool predicted_sign_contexts = true;
  bool tangential_prediction = true;
  unsigned block_size = 4;        // the unit (smallest) block
  unsigned macroblock_size = 16;  // block_size * 2^split_levels()
  double motion_step = 1.0 / 64;
  Likelihood_ellipsoid ellipsoid;
  Lloyd_quantizer lloyd;

  Prediction_parameters() = default;
  /// The encoder's choices (the Lloyd levels are fitted per frame).
  explicit Prediction_parameters(const Encoder_options& o)
      : predicted_sign_contexts(o.predicted_sign_contexts), tangential_prediction(o.tangential_prediction),
        block_size(o.motion.min_block_size), macroblock_size(o.motion.block_size), motion_step(o.motion_step),
        ellipsoid(o.ellipsoid) {}

  std::vector<std::uint8_t> bytes() const {
    Byte_writer w;
    w.put(std::uint8_t(predicted_sign_contexts));
    w.put(std::uint8_t(tangential_prediction));
    w.put(std::uint8_t(block_size));
    w.put(std::uint8_t(macroblock_size));
    w.put(motion_step);
    w.put(ellipsoid.normal_radius);
    w.put(ellipsoid.tangential_radius);
    for (std::int8_t o : lloyd.offsets()) w.put(o);
    return std::move(w.bytes);
  }
  static Prediction_parameters read(const std::vector<std::uint8_t>& b) {
    Byte_reader r(b.data(), b.size());
    Prediction_parameters p;
    const auto contexts = r.get<std::uint8_t>("the connectivity coding");
    p.predicted_sign_contexts = contexts == 1;
    const auto tangential = r.get<std::uint8_t>("the vertex prediction");
    p.tangential_prediction = tangential == 1;
    p.block_size = r.get<std::uint8_t>("the block size");
    p.macroblock_size = r.get<std::uint8_t>("the macroblock size");
    p.motion_step = r.get<double>("the motion step");
    p.ellipsoid.normal_radius = r.get<double>("an ellipsoid radius");
    p.ellipsoid.tangential_radius = r.get<double>("an ellipsoid radius");
    std::array<std::int8_t, Lloyd_quantizer::levels> offsets;
    for (auto& o : offsets) o = r.get<std::int8_t>("the Lloyd levels");
    p.lloyd = Lloyd_quantizer(offsets);
    const unsigned ratio = p.block_size ? p.macroblock_size / p.block_size : 0;
    if (r.remaining() != 0 || contexts > 1 || tangential > 1 || p.block_size < 2 || p.block_size > 128 ||
        p.macroblock_size > 128 || ratio == 0 || p.macroblock_size % p.block_size != 0 || (ratio & (ratio - 1)) != 0 ||
        !(p.motion_step >= min_quantization_step && p.motion_step <= 1) ||
        !(p.ellipsoid.normal_radius > 0 && p.ellipsoid.normal_radius <= 4) ||
        !(p.ellipsoid.tangential_radius > 0 && p.ellipsoid.tangential_radius <= 4) ||
        std::any_of(offsets.begin(), offsets.end(), [](std::int8_t o) { return o == -128; }))
      throw Corrupt_stream("bad prediction parameters");
    return p;
  }
  /// Octree levels between a macroblock and a unit block.
  unsigned split_levels() const {
    unsigned l = 0;
    while ((block_size << l) < macroblock_size) ++l;
    return l;
  }
  /// Largest motion vector component, in motion steps (twice the grid).
  std::int32_t motion_limit(int exponent) const {
    return std::int32_t(std::min(1e9, std::ldexp(2.0, exponent) / motion_step));
  }
};

}  // namespace internal

}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
