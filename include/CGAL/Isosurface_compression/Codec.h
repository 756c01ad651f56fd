// SPDX-License-Identifier: LGPL-3.0-or-later
// The isosurface codec: a sequence of (volume, isovalue) frames to one stream and back.
//
// An I-frame is coded statically (Lee, Desbrun, Schroeder 2003): sign grid -> octree
// (Sign_octree.h) -> connectivity streams (Connectivity_coder.h); dual-contouring vertices
// of the crossed grid cells (dual_contouring.h) -> local-frame residuals (Geometry_coder.h);
// all in the container of Stream.h. Decoding may stop after any octree level L: the surface
// of the sign grid at spacing 2^(n-L), vertices at their predicted positions; at L = n the
// coded geometry and triangulation flips are applied.
// Quantization: normal_step (lattice units, i.e. voxels) and tangential_step =
// tangential_factor * normal_step; or, with bits_per_vertex > 0 (frame-by-frame coding only),
// the normal step whose total rate (connectivity + geometry) is closest to that target, found
// by bisection on log(step).
// Time-varying coding (Coding_mode::motion_prediction, the text's sections 2.3-2.4): after the
// first frame, each frame is also coded as a P-frame: the same static connectivity, block
// motion estimated against the previous decoded surface (Motion_estimation.h), coded
// (Motion_coder.h), and the vertices predicted from the motion-compensated previous surface
// (Vertex_prediction.h) with their residuals in two streams (Geometry_coder.h). The encoder
// keeps whichever of the I- and P-coding is smaller (so a frame the previous one does not
// explain costs what static coding costs), and codes an I-frame every `gop` frames so that a
// stream can be entered there. Encoder and decoder predict from the same decoded frame, so
// errors do not accumulate: every frame is within its own quantization bound.
#ifndef CGAL_ISOSURFACE_COMPRESSION_CODEC_H
#define CGAL_ISOSURFACE_COMPRESSION_CODEC_H

#include <CGAL/Isosurface_compression/Connectivity_coder.h>
#include <CGAL/Isosurface_compression/Geometry_coder.h>
#include <CGAL/Isosurface_compression/Motion_coder.h>
#include <CGAL/Isosurface_compression/Motion_estimation.h>
#include <CGAL/Isosurface_compression/Sign_octree.h>
#include <CGAL/Isosurface_compression/Sign_prediction.h>
#include <CGAL/Isosurface_compression/Stream.h>
#include <CGAL/Isosurface_compression/dual_contouring.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {

/// Frame-by-frame: every frame an I-frame; motion prediction: P-frames where they pay.
enum class Coding_mode { frame_by_frame, motion_prediction };

struct Encoder_options {
  /// Quantization step of the normal residual component, in voxels.
  double normal_step = 1.0 / 32;
  /// Tangential step = tangential_factor * normal step (>= 1).
  double tangential_factor = 4;
  /// If > 0, the target bits per vertex (all sections); overrides normal_step. Frame-by-frame
  /// coding only (a P-frame's rate depends on the previous frame's step).
  double bits_per_vertex = 0;
  Coding_mode mode = Coding_mode::motion_prediction;
  /// Motion prediction: an I-frame every `gop` frames (0: only the first frame is forced).
  std::size_t gop = 0;
  /// Quantization step of the motion vector components, in voxels.
  double motion_step = 1.0 / 64;
  /// P-frames: code the connectivity in the contexts of the motion-compensated predicted
  /// signs (Sign_prediction.h); false: statically, as the text does.
  bool predicted_sign_contexts = true;
  /// P-frames: predict the tangential components of the predicted vertices too
  /// (Vertex_prediction.h); false: the normal component only, as the text does.
  bool tangential_prediction = true;
  Motion_options motion;
  Likelihood_ellipsoid ellipsoid;
};

struct Frame_statistics {
  Frame_type type = Frame_type::intra;
  std::size_t vertices = 0;
  /// geometry_bytes: the static (I-frame) or unpredicted (P-frame) vertex residuals.
  std::size_t point_bytes = 0, leaf_bytes = 0, geometry_bytes = 0, diagonal_bytes = 0;
  /// P-frames: prediction parameters and motion vectors, predicted vertex residuals.
  std::size_t parameter_bytes = 0, motion_bytes = 0, predicted_geometry_bytes = 0;
  /// P-frames: blocks holding vertices, those with a motion vector, predicted vertices.
  std::size_t blocks = 0, predicted_blocks = 0, predicted_vertices = 0;
  /// Section bytes of the two codings the encoder compared (0 where not tried).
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

/// One input frame: a volume (not copied; must outlive the call) and its isovalue.
struct Volume_frame {
  const Scalar_grid* volume = nullptr;
  double isovalue = 0;
};

/// Encoder-side result of one frame, in lattice units (for tests and measurements).
struct Encoded_frame {
  Frame_record record;
  Frame_statistics statistics;
  Sign_grid signs;
  std::vector<Cell_key> cells;  // crossed grid cells, stream order
  std::vector<std::array<double, 3>> exact_positions, decoded_positions;
  std::vector<bool> exact_diagonals;
  /// What the decoder reconstructs (positions and triangles).
  Triangle_soup decoded_surface() const {
    std::size_t next = 0;
    return internal::contour_cells(signs, cells, 1, decoded_positions,
                                   [&](const std::vector<internal::Vec3>&, const std::array<std::uint32_t, 4>&) {
                                     return bool(exact_diagonals[next++]);
                                   });
  }
};

inline void check_options(const Encoder_options& o) {
  if (!(o.normal_step >= min_quantization_step && o.normal_step <= 1))
    throw Invalid_input("normal quantization step must be in [1e-6, 1] voxel");
  if (!(o.tangential_factor >= 1) || !(o.normal_step * o.tangential_factor <= 1))
    throw Invalid_input("tangential factor must be >= 1 and the tangential step <= 1 voxel");
  if (!(o.bits_per_vertex >= 0) || !std::isfinite(o.bits_per_vertex))
    throw Invalid_input("bits per vertex must be a finite number >= 0");
  if (o.bits_per_vertex > 0 && o.mode == Coding_mode::motion_prediction)
    throw Invalid_input("a bits-per-vertex target needs frame-by-frame coding; give a step instead");
  if (!(o.motion_step >= min_quantization_step && o.motion_step <= 1))
    throw Invalid_input("motion quantization step must be in [1e-6, 1] voxel");
  if (o.motion.block_size < 2 || o.motion.block_size > 128)
    throw Invalid_input("macroblock size must be in 2..128 voxels");
  if (o.motion.min_block_size < 2 || o.motion.block_size % o.motion.min_block_size != 0 ||
      ((o.motion.block_size / o.motion.min_block_size) & (o.motion.block_size / o.motion.min_block_size - 1)) != 0)
    throw Invalid_input("the smallest block size must be at least 2 voxels and the macroblock size divided by a "
                        "power of two");
  if (o.motion.search_radius < 0 || o.motion.search_radius > 64 || o.motion.search_samples == 0 ||
      o.motion.max_iterations < 0 || !(o.motion.max_registration_error > 0))
    throw Invalid_input("bad motion search parameters");
  if (!(o.ellipsoid.normal_radius > 0 && o.ellipsoid.normal_radius <= 4) ||
      !(o.ellipsoid.tangential_radius > 0 && o.ellipsoid.tangential_radius <= 4))
    throw Invalid_input("likelihood ellipsoid radii must be in (0, 4] voxels");
}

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
    exact_diagonals = Isosurface_compression::exact_diagonals(signs, cells, exact_positions);
  }
  Sign_grid signs;
  Sign_octree tree;  // also codes a P-frame's connectivity in the predicted-sign contexts
  Connectivity_streams connectivity;
  std::vector<Cell_key> cells;
  Vertex_neighbourhoods neighbourhoods;
  std::vector<Vec3> exact_positions, exact_normals;
  std::vector<bool> exact_diagonals;
};

inline Encoded_frame start_frame(const Frame_analysis& a, double isovalue, const Quantization& q) {
  Encoded_frame out;
  out.signs = a.signs;
  out.cells = a.cells;
  out.exact_positions = a.exact_positions;
  out.exact_diagonals = a.exact_diagonals;
  out.record.isovalue = isovalue;
  out.record.normal_step = q.normal_step;
  out.record.tangential_step = q.tangential_step;
  out.record.vertex_count = std::uint32_t(a.exact_positions.size());
  out.statistics.vertices = a.exact_positions.size();
  out.statistics.point_bytes = a.connectivity.points.size();
  out.statistics.leaf_bytes = a.connectivity.leaf_bits.size();
  out.statistics.normal_step = q.normal_step;
  out.statistics.tangential_step = q.tangential_step;
  return out;
}

inline Quantization quantization(const Encoder_options& o, double normal_step) {
  return {normal_step, std::min(1.0, normal_step * o.tangential_factor)};
}

/// Codes an analysed frame statically.
inline Encoded_frame encode_intra(const Frame_analysis& a, double isovalue, const Encoder_options& options) {
  std::vector<Vec3> decoded;
  auto code = [&](double normal_step, std::vector<std::uint8_t>& bytes) {
    const Quantization q = quantization(options, normal_step);
    decoded = a.exact_positions;
    bytes = encode_geometry(a.signs, a.cells, a.neighbourhoods, q, a.exact_normals, decoded);
    return q;
  };
  std::vector<std::uint8_t> geometry;
  Quantization q;
  const std::size_t n = a.exact_positions.size();
  if (options.bits_per_vertex > 0 && n > 0) {
    const double target_bytes = options.bits_per_vertex * double(n) / 8 -
                                double(a.connectivity.points.size() + a.connectivity.leaf_bits.size());
    double lo = std::log(min_quantization_step), hi = std::log(1.0 / options.tangential_factor);
    for (int it = 0; it < 30; ++it) {  // geometry bytes decrease as the step grows
      const double mid = 0.5 * (lo + hi);
      code(std::exp(mid), geometry);
      (double(geometry.size()) > target_bytes ? lo : hi) = mid;
    }
    q = code(std::exp(hi), geometry);
  } else {
    q = code(options.normal_step, geometry);
  }
  Encoded_frame out = start_frame(a, isovalue, q);
  out.decoded_positions = std::move(decoded);
  std::vector<std::uint8_t> diagonals = encode_diagonals(a.signs, a.cells, out.decoded_positions, a.exact_diagonals);
  out.statistics.geometry_bytes = geometry.size();
  out.statistics.diagonal_bytes = diagonals.size();
  out.record.sections = {a.connectivity.points, a.connectivity.leaf_bits, std::move(geometry), std::move(diagonals)};
  return out;
}

/// The parameters a P-frame's decoder needs besides the steps (its third section).
struct Prediction_parameters {
  bool predicted_sign_contexts = true;
  bool tangential_prediction = true;
  unsigned block_size = 4;        // the unit (smallest) block
  unsigned macroblock_size = 16;  // block_size * 2^split_levels()
  double motion_step = 1.0 / 64;
  Likelihood_ellipsoid ellipsoid;
  Lloyd_quantizer lloyd;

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

/// The blocks holding the vertices of `cells` (sorted keys) and each vertex's block index.
inline std::vector<Cell_key> vertex_blocks(const Sign_grid& g, const std::vector<Cell_key>& cells,
                                           unsigned block_size, std::vector<std::uint32_t>* of_vertex) {
  std::vector<Cell_key> per_vertex;
  for_each_cell_vertex(g, cells, 1, [&](std::size_t, const std::array<std::uint32_t, 3>& o, unsigned, unsigned) {
    per_vertex.push_back(block_of(o, block_size));
  });
  std::vector<Cell_key> blocks = per_vertex;
  std::sort(blocks.begin(), blocks.end());
  blocks.erase(std::unique(blocks.begin(), blocks.end()), blocks.end());
  if (of_vertex)
    for (Cell_key b : per_vertex)
      of_vertex->push_back(std::uint32_t(std::lower_bound(blocks.begin(), blocks.end(), b) - blocks.begin()));
  return blocks;
}

/// The predictor of a P-frame: the motion of the vertex's block, then Vertex_predictor; none
/// in no-motion blocks. (Interpolating the motion between neighbouring blocks, as video
/// coders' overlapped block compensation does, was tried and lost 3-5% on the metaball
/// sequences: neighbouring blocks often hold different, independently moving blobs.)
/// Counts the predicted vertices.
class Block_predictor {
public:
  Block_predictor(const Reference_surface& reference, const Prediction_parameters& p,
                  const std::vector<Cell_key>& blocks, const std::vector<Quantized_motion>& motion)
      : predictor_(reference, p.ellipsoid), block_size_(p.block_size), motion_step_(p.motion_step),
        tangential_(p.tangential_prediction), blocks_(blocks), motion_(motion) {}

  std::optional<Vertex_prediction> operator()(const std::array<std::uint32_t, 3>& o, unsigned config, unsigned patch) {
    const auto it = std::lower_bound(blocks_.begin(), blocks_.end(), block_of(o, block_size_));
    const Quantized_motion& m = motion_[std::size_t(it - blocks_.begin())];
    if (!m) return std::nullopt;
    const Vec3 T{{(*m)[0] * motion_step_, (*m)[1] * motion_step_, (*m)[2] * motion_step_}};
    auto prediction = predictor_.predict(o, config, patch, T);
    if (prediction && !tangential_) prediction->position.reset();
    predicted_ += prediction.has_value();
    return prediction;
  }
  double normal_coordinate(const Vertex_prediction& p, const Vec3& b, const Vec3& n) const {
    return predictor_.normal_coordinate(p, b, n);
  }
  std::size_t predicted() const { return predicted_; }

private:
  Vertex_predictor predictor_;
  unsigned block_size_;
  double motion_step_;
  bool tangential_;
  const std::vector<Cell_key>& blocks_;
  const std::vector<Quantized_motion>& motion_;
  std::size_t predicted_ = 0;
};

/// Codes an analysed frame as a P-frame predicted from `reference` (the previous decoded
/// frame) and `previous` (the squared distance to it); `motion_field` holds the previous
/// frame's estimated motion (search candidates) and receives this frame's.
inline Encoded_frame encode_predicted(const Frame_analysis& a, double isovalue, const Encoder_options& options,
                                      const Reference_surface& reference, Squared_distance_approximant& previous,
                                      std::map<Cell_key, Block_motion>& motion_field) {
  const Quantization q = quantization(options, options.normal_step);
  Prediction_parameters p;
  p.predicted_sign_contexts = options.predicted_sign_contexts;
  p.tangential_prediction = options.tangential_prediction;
  p.block_size = options.motion.min_block_size;
  p.macroblock_size = options.motion.block_size;
  p.motion_step = options.motion_step;
  p.ellipsoid = options.ellipsoid;
  std::vector<std::uint32_t> block_of_vertex;
  const std::vector<Cell_key> blocks = vertex_blocks(a.signs, a.cells, p.block_size, &block_of_vertex);
  std::vector<Cell_key> vertex_block_keys;
  for (std::uint32_t b : block_of_vertex) vertex_block_keys.push_back(blocks[b]);
  const auto estimated =
      estimate_block_motion(a.exact_positions, vertex_block_keys, previous, options.motion, &motion_field,
                            Motion_rate{options.normal_step, options.motion_step});
  const std::int32_t limit = p.motion_limit(a.signs.exponent());
  std::vector<Quantized_motion> motion(blocks.size());
  std::vector<std::uint8_t> leaf_level(blocks.size());
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const Block_motion& m = estimated.at(blocks[i]);
    while ((p.block_size << leaf_level[i]) < m.size) ++leaf_level[i];
    if (!m.has_motion) continue;
    std::array<std::int32_t, 3> v;
    for (int k = 0; k < 3; ++k)
      v[k] = std::int32_t(std::clamp<double>(std::round(m.translation[k] / p.motion_step), -limit, limit));
    motion[i] = v;
  }
  motion_field = estimated;
  std::vector<std::uint8_t> motion_bytes = encode_motion(blocks, p.split_levels(), motion, leaf_level, limit);
  Connectivity_streams connectivity = a.connectivity;
  if (p.predicted_sign_contexts) {
    const Motion_compensated_signs prediction(reference, p.block_size, p.motion_step, blocks, motion);
    encode_connectivity(a.signs, a.tree, connectivity, &prediction);
  }
  // Lloyd levels from a first pass over the residuals (the thresholds, hence the residual
  // indices, do not depend on the levels), then the real pass.
  std::vector<double> residuals;
  {
    std::vector<Vec3> positions = a.exact_positions;
    Bit_encoder u, v;
    Block_predictor predict(reference, p, blocks, motion);
    code_geometry(u, v, a.signs, a.cells, a.neighbourhoods, q, p.lloyd, predict, positions, &residuals,
                  &a.exact_normals);
  }
  p.lloyd = Lloyd_quantizer::fit(residuals);
  Encoded_frame out = start_frame(a, isovalue, q);
  out.record.type = Frame_type::predicted;
  out.decoded_positions = a.exact_positions;
  Bit_encoder unpredicted, predicted;
  Block_predictor predict(reference, p, blocks, motion);
  code_geometry(unpredicted, predicted, a.signs, a.cells, a.neighbourhoods, q, p.lloyd, predict,
                out.decoded_positions, nullptr, &a.exact_normals);
  std::vector<std::uint8_t> diagonals = encode_diagonals(a.signs, a.cells, out.decoded_positions, a.exact_diagonals);
  std::vector<std::uint8_t> parameters = p.bytes();
  std::vector<std::uint8_t> predicted_bytes = predicted.coder.finish(), unpredicted_bytes = unpredicted.coder.finish();
  Frame_statistics& s = out.statistics;
  s.type = Frame_type::predicted;
  s.intra_connectivity_bytes = s.connectivity_bytes();
  s.point_bytes = connectivity.points.size();
  s.leaf_bytes = connectivity.leaf_bits.size();
  s.parameter_bytes = parameters.size();
  s.motion_bytes = motion_bytes.size();
  s.predicted_geometry_bytes = predicted_bytes.size();
  s.geometry_bytes = unpredicted_bytes.size();
  s.diagonal_bytes = diagonals.size();
  s.blocks = blocks.size();
  s.predicted_blocks = std::size_t(std::count_if(motion.begin(), motion.end(), [](const Quantized_motion& m) { return m.has_value(); }));
  s.predicted_vertices = predict.predicted();
  out.record.sections = {std::move(connectivity.points), std::move(connectivity.leaf_bits), std::move(parameters),
                         std::move(motion_bytes), std::move(predicted_bytes), std::move(unpredicted_bytes),
                         std::move(diagonals)};
  return out;
}

}  // namespace internal

/// Codes one frame statically.
inline Encoded_frame encode_frame(const Signed_field& field, double isovalue, const Encoder_options& options) {
  check_options(options);
  return internal::encode_intra(internal::Frame_analysis(field), isovalue, options);
}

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
  Stream_contents s;
  const Scalar_grid& first = *frames.front().volume;
  s.header.inside = inside;
  s.header.spacing = first.spacing;
  for (int k = 0; k < 3; ++k) s.header.dims[k] = std::uint32_t(first.dims[k]);
  Encoded_stream out;
  std::optional<Reference_surface> reference;
  std::map<Cell_key, Block_motion> motion_field;  // the last estimated one, search candidates
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Scalar_grid& v = *frames[i].volume;
    if (v.dims != first.dims)
      throw Invalid_input("frame " + std::to_string(i) + " has other dimensions than frame 0");
    const Signed_field field(v, frames[i].isovalue, inside);
    s.header.exponent = field.exponent();
    const internal::Frame_analysis a(field);
    Encoded_frame f = internal::encode_intra(a, frames[i].isovalue, options);
    const bool forced_intra = options.gop > 0 && i % options.gop == 0;
    if (options.mode == Coding_mode::motion_prediction && !forced_intra && reference) {
      Squared_distance_approximant previous(reference->surface());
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

/// One decoded frame: the surface in lattice units (to_world() maps it) and its sign grid.
struct Decoded_frame {
  double isovalue = 0;
  Decoded_connectivity connectivity;
  Triangle_soup mesh;
};

namespace internal {

/// decode_frame(); at full resolution it also hands the frame's Cell_vertices (built once for
/// the geometry's contouring) to `cells` if given, for the next frame's Reference_surface.
inline Decoded_frame decode_frame(const Stream_header& header, const Frame_record& record, int level,
                                  const Reference_surface* previous, std::optional<Cell_vertices>* cells) {
  const int n = header.exponent;
  if (level < 0) level = n;
  if (level > n)
    throw Invalid_input("level " + std::to_string(level) + " exceeds the octree depth " +
                        std::to_string(n));
  const bool predicted = record.type == Frame_type::predicted;
  std::optional<internal::Prediction_parameters> p;
  if (predicted) p = internal::Prediction_parameters::read(record.sections[2]);
  // The levels coded with predicted signs (none in I-frames) need the previous frame.
  const int first_predicted_level =
      p && p->predicted_sign_contexts ? Motion_compensated_signs::first_level(n, p->block_size) : n;
  if (predicted && (level == n || level > first_predicted_level) && !previous)
    throw Corrupt_stream("a P-frame without its previous frame (decode from an I-frame)");
  Decoded_frame out;
  out.isovalue = record.isovalue;
  // With predicted-sign contexts the motion is decoded mid-way through the connectivity, for
  // the blocks of its first predicted level, and reused for the geometry.
  std::vector<Cell_key> predicted_blocks;
  std::vector<Quantized_motion> motion;
  std::optional<Motion_compensated_signs> sign_prediction;
  out.connectivity = decode_connectivity(
      Connectivity_streams{record.sections[0], record.sections[1]}, n, level, record.vertex_count,
      first_predicted_level, [&](const std::vector<Cell_key>& cells) {
        predicted_blocks = Motion_compensated_signs::blocks_of_cells(cells, p->block_size);
        motion = decode_motion(record.sections[3], predicted_blocks, p->split_levels(), p->motion_limit(n));
        sign_prediction.emplace(*previous, p->block_size, p->motion_step, predicted_blocks, motion);
        return &*sign_prediction;
      });
  const Sign_grid& g = out.connectivity.signs;
  const std::uint32_t size = std::uint32_t(1) << (n - level);
  std::vector<Cell_key> crossed;
  for (Cell_key k : out.connectivity.cells) {
    const unsigned c = cell_configuration(g, cell_origin(k), size);
    if (c != 0 && c != 255) crossed.push_back(k);
  }
  if (level < n) {
    out.mesh = internal::contour_cells(g, crossed, size, internal::predicted_positions(g, crossed, size));
    return out;
  }
  Cell_vertices index(g, crossed);
  if (index.vertex_count() != record.vertex_count)
    throw Corrupt_stream("vertex count does not match the connectivity");
  Vertex_neighbourhoods neighbourhoods(std::move(index), crossed);
  const Quantization q{record.normal_step, record.tangential_step};
  // The decoded surface: the positions and the triangulation corrected by the flip stream.
  auto contour = [&](const std::vector<std::uint8_t>& flips, std::vector<Vec3> positions) {
    Bit_decoder coder{Range_decoder(flips.data(), flips.size())};
    Diagonal_split<Bit_decoder> split{coder};
    out.mesh = contour_cells(neighbourhoods.index(), crossed, std::move(positions), split);
    if (cells) cells->emplace(neighbourhoods.take_index());
  };
  if (!predicted) {
    contour(record.sections[3], decode_geometry(record.sections[2], g, crossed, neighbourhoods, q));
    return out;
  }
  const std::vector<Cell_key> blocks = vertex_blocks(g, crossed, p->block_size, nullptr);
  if (sign_prediction && blocks != predicted_blocks)
    throw Corrupt_stream("the connectivity's macroblocks are not those of its vertices");
  if (!sign_prediction) motion = decode_motion(record.sections[3], blocks, p->split_levels(), p->motion_limit(n));
  std::vector<Vec3> positions(record.vertex_count, {{0, 0, 0}});
  Bit_decoder predicted_coder{Range_decoder(record.sections[4].data(), record.sections[4].size())};
  Bit_decoder unpredicted_coder{Range_decoder(record.sections[5].data(), record.sections[5].size())};
  Block_predictor predict(*previous, *p, blocks, motion);
  code_geometry(unpredicted_coder, predicted_coder, g, crossed, neighbourhoods, q, p->lloyd, predict, positions);
  check_inside_grid(positions, g, q);
  contour(record.sections[6], std::move(positions));
  return out;
}

}  // namespace internal

/// Decodes frame `record` of a stream with `header`, up to octree level `level` (-1 = all).
/// A P-frame decoded in full needs the previous frame's decoded surface, `previous`.
inline Decoded_frame decode_frame(const Stream_header& header, const Frame_record& record,
                                  int level = -1, const Reference_surface* previous = nullptr) {
  return internal::decode_frame(header, record, level, previous, nullptr);
}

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
