// SPDX-License-Identifier: LGPL-3.0-or-later
// What a P- or B-frame's motion section holds, read from the stream alone (no reference frame,
// no vertex decoded): its unit blocks by mode, its block-motion leaves (the octree leaves of its
// macroblocks, internal/Motion_coder.h), those with a vector and those with an affine part.
// `isocodec info` prints it; it confirms from a stream what the encoder's Frame_statistics
// reported (affine_blocks, predicted_blocks, ...), e.g. that --motion affine was used.
#ifndef CGAL_ISOSURFACE_COMPRESSION_MOTION_STATISTICS_H
#define CGAL_ISOSURFACE_COMPRESSION_MOTION_STATISTICS_H

#include <CGAL/Isosurface_compression/Stream.h>
#include <CGAL/Isosurface_compression/internal/Predicted_coding.h>

#include <cstddef>
#include <cstdint>
#include <set>
#include <utility>

namespace CGAL {
namespace Isosurface_compression {

/// The motion of one P- or B-frame (zeros for an I-frame). Unit-block counts are those of
/// Frame_statistics (blocks, predicted_blocks, backward_blocks, bidirectional_blocks,
/// affine_blocks); a leaf is one coded motion: a set of unit blocks sharing a vector per
/// reference (edge 2^k unit blocks, k from 0 to the macroblock's split levels).
struct Motion_statistics {
  std::size_t blocks = 0, predicted_blocks = 0, backward_blocks = 0, bidirectional_blocks = 0, affine_blocks = 0;
  /// Leaves, leaves with a vector towards either reference, leaves with an affine part towards
  /// either reference (affine_leaves <= motion_leaves <= leaves).
  std::size_t leaves = 0, motion_leaves = 0, affine_leaves = 0;
};

/// The motion statistics of frame `record` of a stream with `header`. Throws Corrupt_stream on
/// a corrupt P- or B-frame. Cost: the frame's connectivity decoded down to the level where its
/// motion is coded (in full where it is coded statically) and its motion section.
inline Motion_statistics motion_statistics(const Stream_header& header, const Frame_record& record) {
  Motion_statistics s;
  if (record.type == Frame_type::intra) return s;
  const internal::Decoded_motion_field f = internal::decode_motion_field(header, record);
  s.blocks = f.blocks.size();
  std::set<std::pair<std::uint8_t, Cell_key>> leaves, moving, affine;
  for (std::size_t i = 0; i < f.blocks.size(); ++i) {
    const internal::Block_vectors& m = f.motion[i];
    const internal::Block_affine_parts& g = f.gradients.gradient[i];
    s.predicted_blocks += m[0] || m[1];
    s.backward_blocks += !m[0] && m[1];
    s.bidirectional_blocks += m[0] && m[1];
    s.affine_blocks += g[0] || g[1];
    // A leaf: its level and its origin in leaf edges (the units of a leaf share both).
    const std::uint8_t level = f.gradients.leaf_level[i];
    const auto u = cell_origin(f.blocks[i]);
    const auto leaf = std::make_pair(level, cell_key(u[0] >> level, u[1] >> level, u[2] >> level));
    leaves.insert(leaf);
    if (m[0] || m[1]) moving.insert(leaf);
    if (g[0] || g[1]) affine.insert(leaf);
  }
  s.leaves = leaves.size();
  s.motion_leaves = moving.size();
  s.affine_leaves = affine.size();
  return s;
}

}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
