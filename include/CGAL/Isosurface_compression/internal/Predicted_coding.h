// SPDX-License-Identifier: LGPL-3.0-or-later
// P-frame coding, encoder and decoder (the text's sections 2.3-2.4): a frame's static
// connectivity, block motion estimated against the previous decoded surface
// (internal/Motion_estimation.h) and coded (internal/Motion_coder.h), the connectivity coded
// in the contexts of the motion-compensated predicted signs (internal/Sign_prediction.h), and
// the vertices predicted from the motion-compensated previous surface
// (internal/Vertex_prediction.h) with their residuals in two streams
// (internal/Geometry_coder.h). Encoder and decoder predict from the same decoded frame, so
// errors do not accumulate: every frame is within its own quantization bound.
#ifndef CGAL_ISOSURFACE_COMPRESSION_INTERNAL_PREDICTED_CODING_H
#define CGAL_ISOSURFACE_COMPRESSION_INTERNAL_PREDICTED_CODING_H

#include <CGAL/Isosurface_compression/Encoder_options.h>
#include <CGAL/Isosurface_compression/Reference_surface.h>
#include <CGAL/Isosurface_compression/Static_decoder.h>
#include <CGAL/Isosurface_compression/Static_encoder.h>
#include <CGAL/Isosurface_compression/Stream.h>
#include <CGAL/Isosurface_compression/internal/Frame_analysis.h>
#include <CGAL/Isosurface_compression/internal/Motion_coder.h>
#include <CGAL/Isosurface_compression/internal/Motion_estimation.h>
#include <CGAL/Isosurface_compression/internal/Sign_prediction.h>
#include <CGAL/Isosurface_compression/internal/Squared_distance_approximant.h>
#include <CGAL/Isosurface_compression/internal/Vertex_prediction.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {
namespace internal {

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
  Prediction_parameters p(options);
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

/// Decodes P-frame `record` predicted from `previous` (null: refused where it is needed) as
/// decode_intra() does an I-frame. With predicted-sign contexts the motion is decoded mid-way
/// through the connectivity, for the blocks of its first predicted level, and reused for the
/// geometry.
inline Decoded_frame decode_predicted(const Stream_header& header, const Frame_record& record, int level,
                                      const Reference_surface* previous, std::optional<Cell_vertices>* cells) {
  const int n = header.exponent;
  level = checked_level(n, level);
  const Prediction_parameters p = Prediction_parameters::read(record.sections[2]);
  // The levels coded with predicted signs need the previous frame.
  const int first_predicted_level =
      p.predicted_sign_contexts ? Motion_compensated_signs::first_level(n, p.block_size) : n;
  if ((level == n || level > first_predicted_level) && !previous)
    throw Corrupt_stream("a P-frame without its previous frame (decode from an I-frame)");
  Decoded_frame out;
  out.isovalue = record.isovalue;
  std::vector<Cell_key> predicted_blocks;
  std::vector<Quantized_motion> motion;
  std::optional<Motion_compensated_signs> sign_prediction;
  out.connectivity = decode_connectivity(
      Connectivity_streams{record.sections[0], record.sections[1]}, n, level, record.vertex_count,
      first_predicted_level, [&](const std::vector<Cell_key>& cells_of_level) {
        predicted_blocks = Motion_compensated_signs::blocks_of_cells(cells_of_level, p.block_size);
        motion = decode_motion(record.sections[3], predicted_blocks, p.split_levels(), p.motion_limit(n));
        sign_prediction.emplace(*previous, p.block_size, p.motion_step, predicted_blocks, motion);
        return &*sign_prediction;
      });
  decode_surface(record, n, record.sections[6],
                 [&](const Vertex_neighbourhoods& neighbourhoods, const std::vector<Cell_key>& crossed,
                     const Quantization& q) {
                   const Sign_grid& g = out.connectivity.signs;
                   const std::vector<Cell_key> blocks = vertex_blocks(g, crossed, p.block_size, nullptr);
                   if (sign_prediction && blocks != predicted_blocks)
                     throw Corrupt_stream("the connectivity's macroblocks are not those of its vertices");
                   if (!sign_prediction)
                     motion = decode_motion(record.sections[3], blocks, p.split_levels(), p.motion_limit(n));
                   std::vector<Vec3> positions(record.vertex_count, {{0, 0, 0}});
                   Bit_decoder predicted_coder{Range_decoder(record.sections[4].data(), record.sections[4].size())};
                   Bit_decoder unpredicted_coder{Range_decoder(record.sections[5].data(), record.sections[5].size())};
                   Block_predictor predict(*previous, p, blocks, motion);
                   code_geometry(unpredicted_coder, predicted_coder, g, crossed, neighbourhoods, q, p.lloyd, predict,
                                 positions);
                   check_inside_grid(positions, g, q);
                   return positions;
                 },
                 cells, out);
  return out;
}

}  // namespace internal
}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
