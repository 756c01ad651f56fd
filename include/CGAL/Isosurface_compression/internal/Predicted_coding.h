// SPDX-License-Identifier: LGPL-3.0-or-later
// P- and B-frame coding, encoder and decoder (the text's sections 2.3-2.4): a frame's static
// connectivity, block motion estimated against the previous decoded surface
// (internal/Motion_estimation.h) and coded (internal/Motion_coder.h), the connectivity coded
// in the contexts of the motion-compensated predicted signs (internal/Sign_prediction.h), and
// the vertices predicted from the motion-compensated previous surface
// (internal/Vertex_prediction.h) with their residuals in two streams
// (internal/Geometry_coder.h). A B-frame does the same with its previous and next reference
// frames, each block's mode (static, forward, backward, bidirectional) chosen by the motion
// estimation's rate model. Encoder and decoder predict from the same decoded frames, so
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

/// The predictor of a P- or B-frame: the motion of the vertex's block, then Vertex_predictor
/// for each reference the block's mode uses; none in static blocks. A bidirectional block
/// predicts the mean of the two predictions (position and normal coordinate), or the one that
/// exists. (Interpolating the motion between neighbouring blocks was tried and lost 3-5% on
/// the metaball sequences: neighbouring blocks often hold different, independently moving
/// blobs. Overlapped block compensation, the mean of a vertex's predictions with its block's
/// and with the neighbouring block's motion in the outermost 1 or 2 cell layers of a block,
/// lost 0.04-0.11% or 0.7-2.5% on the moving and merging blobs and the 4-voxel metaballs at
/// 97^3.) Counts the predicted vertices.
class Block_predictor {
public:
  /// `references`: a P-frame's previous one (the second null) or a B-frame's two.
  Block_predictor(std::array<const Reference_surface*, 2> references, const Prediction_parameters& p,
                  const std::vector<Cell_key>& blocks, const std::vector<Block_vectors>& motion,
                  const Block_gradients* gradients = nullptr)
      : block_size_(p.block_size), motion_step_(p.motion_step), tangential_(p.tangential_prediction),
        blocks_(blocks), motion_(motion), gradients_(gradients) {
    for (int r = 0; r < 2; ++r)
      if (references[r]) predictors_[r].emplace(*references[r], p.ellipsoid);
  }

  std::optional<Vertex_prediction> operator()(const std::array<std::uint32_t, 3>& o, unsigned config, unsigned patch) {
    const Cell_key key = block_of(o, block_size_);
    const auto it = std::lower_bound(blocks_.begin(), blocks_.end(), key);
    const std::size_t index = std::size_t(it - blocks_.begin());
    const Block_vectors& m = motion_[index];
    std::array<std::optional<Vertex_prediction>, 2> by_reference;
    for (unsigned r = 0; r < 2; ++r) {
      if (!m[r]) continue;
      Vec3 T{{(*m[r])[0] * motion_step_, (*m[r])[1] * motion_step_, (*m[r])[2] * motion_step_}};
      std::optional<Affine_motion> affine;
      if (gradients_ && !gradients_->empty()) affine = gradients_->affine(index, r, cell_origin(key), T);
      if (affine) T = affine->at(Vec3{{o[0] + 0.5, o[1] + 0.5, o[2] + 0.5}});
      by_reference[r] = predictors_[r]->predict(o, config, patch, T, affine ? &*affine : nullptr);
      if (by_reference[r]) by_reference[r]->reference = r;
    }
    std::optional<Vertex_prediction> prediction = by_reference[0] ? by_reference[0] : by_reference[1];
    if (by_reference[0] && by_reference[1]) {
      const Vertex_prediction& next = *by_reference[1];
      prediction->next = Next_reference_match{next.previous_vertex, next.motion, next.affine};
      for (int k = 0; k < 3; ++k) (*prediction->position)[k] = 0.5 * ((*prediction->position)[k] + (*next.position)[k]);
      ++bidirectional_;
    }
    if (prediction && !tangential_) prediction->position.reset();
    predicted_ += prediction.has_value();
    return prediction;
  }
  double normal_coordinate(const Vertex_prediction& p, const Vec3& b, const Vec3& n) const {
    const double s = predictors_[p.reference]->normal_coordinate(p, b, n);
    if (!p.next) return s;
    const Vertex_prediction next{p.next->previous_vertex, p.next->motion, std::nullopt, 1, std::nullopt, p.next->affine};
    return 0.5 * (s + predictors_[1]->normal_coordinate(next, b, n));
  }
  std::size_t predicted() const { return predicted_; }
  std::size_t bidirectional() const { return bidirectional_; }

private:
  std::array<std::optional<Vertex_predictor>, 2> predictors_;
  unsigned block_size_;
  double motion_step_;
  bool tangential_;
  const std::vector<Cell_key>& blocks_;
  const std::vector<Block_vectors>& motion_;
  const Block_gradients* gradients_;
  std::size_t predicted_ = 0, bidirectional_ = 0;
};

/// Codes an analysed frame as a P-frame predicted from `references[0]` (the previous decoded
/// reference frame), or as a B-frame predicted from both `references` (the previous and the
/// next decoded reference frame). `motion_references` are the references' squared distances
/// with their search candidates (Motion_estimation.h); `estimated_field`, if given, receives
/// the estimated motion towards the first reference (the next frame's search candidates).
inline Encoded_frame encode_predicted(const Frame_analysis& a, double isovalue, const Encoder_options& options,
                                      std::array<const Reference_surface*, 2> references,
                                      const std::vector<Motion_reference>& motion_references,
                                      std::map<Cell_key, Block_motion>* estimated_field) {
  const Quantization q = quantization(options, options.normal_step);
  const unsigned count = references[1] ? 2 : 1;
  const Frame_type type = count == 2 ? Frame_type::bidirectional : Frame_type::predicted;
  Prediction_parameters p(options);
  std::vector<std::uint32_t> block_of_vertex;
  const std::vector<Cell_key> blocks = vertex_blocks(a.signs, a.cells, p.block_size, &block_of_vertex);
  std::vector<Cell_key> vertex_block_keys;
  for (std::uint32_t b : block_of_vertex) vertex_block_keys.push_back(blocks[b]);
  const auto estimated = estimate_block_motion(a.exact_positions, vertex_block_keys, motion_references, options.motion,
                                               Motion_rate{options.normal_step, options.motion_step});
  const std::int32_t limit = p.motion_limit(a.signs.exponent());
  std::vector<Block_vectors> motion(blocks.size());
  std::vector<std::uint8_t> leaf_level(blocks.size());
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    while ((p.block_size << leaf_level[i]) < estimated[0].at(blocks[i]).size) ++leaf_level[i];
    for (unsigned r = 0; r < count; ++r) {
      const Block_motion& m = estimated[r].at(blocks[i]);
      if (!m.has_motion) continue;
      std::array<std::int32_t, 3> v;
      for (int k = 0; k < 3; ++k)
        v[k] = std::int32_t(std::clamp<double>(std::round(m.translation[k] / p.motion_step), -limit, limit));
      motion[i][r] = v;
    }
  }
  Block_gradients gradients{std::vector<Block_affine_parts>(blocks.size()), leaf_level, p.block_size, p.motion_step};
  for (std::size_t i = 0; i < blocks.size(); ++i)
    for (unsigned r = 0; r < count; ++r) {
      const Block_motion& m = estimated[r].at(blocks[i]);
      if (!m.has_motion || !m.gradient) continue;
      std::array<std::int32_t, 3 * 3> g;
      for (int k = 0; k < 9; ++k)
        g[k] = std::int32_t(std::clamp<double>(std::round((*m.gradient)(k / 3, k % 3) * m.size / p.motion_step),
                                               -limit, limit));
      gradients.gradient[i][r] = g;
    }
  if (estimated_field) *estimated_field = estimated[0];
  std::vector<std::uint8_t> motion_bytes =
      encode_motion(blocks, p.split_levels(), count, motion, leaf_level, limit, &gradients);
  Connectivity_streams connectivity = a.connectivity;
  if (p.predicted_sign_contexts) {
    const Motion_compensated_signs prediction(references, p.block_size, p.motion_step, blocks, motion, gradients);
    encode_connectivity(a.signs, a.tree, connectivity, &prediction);
  }
  // Lloyd levels from a first pass over the residuals (the thresholds, hence the residual
  // indices, do not depend on the levels), then the real pass.
  std::vector<double> residuals;
  {
    std::vector<Vec3> positions = a.exact_positions;
    Bit_encoder u, v;
    Block_predictor predict(references, p, blocks, motion, &gradients);
    code_geometry(u, v, a.signs, a.cells, a.neighbourhoods, q, p.lloyd, predict, positions, &residuals,
                  &a.exact_normals);
  }
  p.lloyd = Lloyd_quantizer::fit(residuals);
  Encoded_frame out = start_frame(a, isovalue, q);
  out.record.type = type;
  out.record.reference = type == Frame_type::predicted;
  out.decoded_positions = a.exact_positions;
  Bit_encoder unpredicted, predicted;
  Block_predictor predict(references, p, blocks, motion, &gradients);
  code_geometry(unpredicted, predicted, a.signs, a.cells, a.neighbourhoods, q, p.lloyd, predict,
                out.decoded_positions, nullptr, &a.exact_normals);
  std::vector<std::uint8_t> diagonals = encode_diagonals(a.signs, a.cells, out.decoded_positions, a.exact_diagonals);
  std::vector<std::uint8_t> parameters = p.bytes();
  std::vector<std::uint8_t> predicted_bytes = predicted.coder.finish(), unpredicted_bytes = unpredicted.coder.finish();
  Frame_statistics& s = out.statistics;
  s.type = type;
  s.intra_connectivity_bytes = s.connectivity_bytes();
  s.point_bytes = connectivity.points.size();
  s.leaf_bytes = connectivity.leaf_bits.size();
  s.parameter_bytes = parameters.size();
  s.motion_bytes = motion_bytes.size();
  s.predicted_geometry_bytes = predicted_bytes.size();
  s.geometry_bytes = unpredicted_bytes.size();
  s.diagonal_bytes = diagonals.size();
  s.blocks = blocks.size();
  for (const Block_vectors& m : motion) {
    s.predicted_blocks += m[0] || m[1];
    s.backward_blocks += !m[0] && m[1];
    s.bidirectional_blocks += m[0] && m[1];
  }
  for (const Block_affine_parts& g : gradients.gradient) s.affine_blocks += g[0] || g[1];
  s.predicted_vertices = predict.predicted();
  s.bidirectional_vertices = predict.bidirectional();
  out.record.sections = {std::move(connectivity.points), std::move(connectivity.leaf_bits), std::move(parameters),
                         std::move(motion_bytes), std::move(predicted_bytes), std::move(unpredicted_bytes),
                         std::move(diagonals)};
  return out;
}

/// Decodes P-frame `record` predicted from `references[0]`, or B-frame `record` predicted from
/// both `references` (null: refused where it is needed), as decode_intra() does an I-frame.
/// With predicted-sign contexts the motion is decoded mid-way through the connectivity, for
/// the blocks of its first predicted level, and reused for the geometry.
inline Decoded_frame decode_predicted(const Stream_header& header, const Frame_record& record, int level,
                                      std::array<const Reference_surface*, 2> references,
                                      std::optional<Cell_vertices>* cells) {
  const int n = header.exponent;
  level = checked_level(n, level);
  const Prediction_parameters p = Prediction_parameters::read(record.sections[2]);
  const unsigned count = record.type == Frame_type::bidirectional ? 2 : 1;
  if (count == 1) references[1] = nullptr;
  // The levels coded with predicted signs need the reference frames.
  const int first_predicted_level =
      p.predicted_sign_contexts ? Motion_compensated_signs::first_level(n, p.block_size) : n;
  if ((level == n || level > first_predicted_level) && (!references[0] || (count == 2 && !references[1])))
    throw Corrupt_stream(count == 1 ? "a P-frame without its previous frame (decode from an I-frame)"
                                    : "a B-frame without its two reference frames (decode from an I-frame)");
  Decoded_frame out;
  out.isovalue = record.isovalue;
  std::vector<Cell_key> predicted_blocks;
  std::vector<Block_vectors> motion;
  Block_gradients gradients{{}, {}, p.block_size, p.motion_step};
  std::optional<Motion_compensated_signs> sign_prediction;
  out.connectivity = decode_connectivity(
      Connectivity_streams{record.sections[0], record.sections[1]}, n, level, record.vertex_count,
      first_predicted_level, [&](const std::vector<Cell_key>& cells_of_level) {
        predicted_blocks = Motion_compensated_signs::blocks_of_cells(cells_of_level, p.block_size);
        motion = decode_motion(record.sections[3], predicted_blocks, p.split_levels(), count, p.motion_limit(n),
                               &gradients);
        sign_prediction.emplace(references, p.block_size, p.motion_step, predicted_blocks, motion, gradients);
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
                     motion = decode_motion(record.sections[3], blocks, p.split_levels(), count, p.motion_limit(n),
                                            &gradients);
                   std::vector<Vec3> positions(record.vertex_count, {{0, 0, 0}});
                   Bit_decoder predicted_coder{Range_decoder(record.sections[4].data(), record.sections[4].size())};
                   Bit_decoder unpredicted_coder{Range_decoder(record.sections[5].data(), record.sections[5].size())};
                   Block_predictor predict(references, p, blocks, motion, &gradients);
                   code_geometry(unpredicted_coder, predicted_coder, g, crossed, neighbourhoods, q, p.lloyd, predict,
                                 positions);
                   check_inside_grid(positions, g, q);
                   return positions;
                 },
                 cells, out);
  return out;
}

/// A P- or B-frame's unit blocks holding vertices (sorted keys), their decoded motion and the
/// leaves' affine parts and levels.
struct Decoded_motion_field {
  std::vector<Cell_key> blocks;
  std::vector<Block_vectors> motion;
  Block_gradients gradients;
};

/// Decodes the motion section of P- or B-frame `record` without its reference frames: with
/// predicted-sign contexts the connectivity is decoded down to the level whose cells give the
/// blocks (Motion_compensated_signs::first_level(), the level decode_predicted() decodes the
/// motion at, which needs no prediction), else in full and the blocks are those of its
/// vertices. Throws Corrupt_stream as decode_predicted() does. Cost: that connectivity decode
/// and the motion section's, no vertex.
inline Decoded_motion_field decode_motion_field(const Stream_header& header, const Frame_record& record) {
  if (record.type == Frame_type::intra) throw Invalid_input("an I-frame has no motion");
  const int n = header.exponent;
  const Prediction_parameters p = Prediction_parameters::read(record.sections[2]);
  const unsigned count = record.type == Frame_type::bidirectional ? 2 : 1;
  const Connectivity_streams streams{record.sections[0], record.sections[1]};
  Decoded_motion_field out;
  out.gradients = Block_gradients{{}, {}, p.block_size, p.motion_step};
  if (p.predicted_sign_contexts) {
    const int level = Motion_compensated_signs::first_level(n, p.block_size);
    const Decoded_connectivity c = decode_connectivity(streams, n, level, record.vertex_count);
    out.blocks = Motion_compensated_signs::blocks_of_cells(c.cells, p.block_size);
  } else {
    const Decoded_connectivity c = decode_connectivity(streams, n, n, record.vertex_count);
    std::vector<Cell_key> crossed;
    for (Cell_key k : c.cells) {
      const unsigned config = cell_configuration(c.signs, cell_origin(k), 1);
      if (config != 0 && config != 255) crossed.push_back(k);
    }
    out.blocks = vertex_blocks(c.signs, crossed, p.block_size, nullptr);
  }
  out.motion = decode_motion(record.sections[3], out.blocks, p.split_levels(), count, p.motion_limit(n), &out.gradients);
  return out;
}

}  // namespace internal
}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
