// SPDX-License-Identifier: LGPL-3.0-or-later
// Coding of the macroblock motion vectors (the text's section 2.4.4).
//
// The blocks holding vertices are known to the decoder from the connectivity; they are coded
// in raster order (z, y, x). Per block: a motion bit (1 = the block has a vector, 0 = a
// no-motion block, coded statically), in a context of how many of its already coded
// neighbours (-x, -y, -z) hold the surface and how many of those have motion (10 contexts);
// then the vector, each component uniformly quantized with the motion step,
//   q_a = round(T_a / step),
// and coded as its difference to the median (three neighbours), the rounded-down mean (two)
// or the value (one) of the neighbours' components, with code_integer() in a context set per
// component and number of neighbours with motion.
#ifndef CGAL_ISOSURFACE_COMPRESSION_MOTION_CODER_H
#define CGAL_ISOSURFACE_COMPRESSION_MOTION_CODER_H

#include <CGAL/Isosurface_compression/Binary_arithmetic_coder.h>
#include <CGAL/Isosurface_compression/Sign_octree.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {

/// A quantized motion vector (units: the motion step); none for a no-motion block.
using Quantized_motion = std::optional<std::array<std::int32_t, 3>>;

namespace internal {

/// Codes (encoder) or decodes (decoder) `motion[i]`, the vector of `blocks[i]` (sorted keys).
/// Decoded components beyond `limit` in magnitude throw Corrupt_stream.
template <class Coder>
void code_motion(Coder& coder, const std::vector<Cell_key>& blocks, std::vector<Quantized_motion>& motion,
                 std::int32_t limit) {
  std::array<Adaptive_bit_model, 10> flag;
  std::array<std::array<Integer_models, 4>, 3> component;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const auto b = cell_origin(blocks[i]);
    unsigned present = 0;
    std::vector<std::array<std::int32_t, 3>> neighbours;
    for (int a = 0; a < 3; ++a) {
      if (b[a] == 0) continue;
      auto n = b;
      --n[a];
      const auto it = std::lower_bound(blocks.begin(), blocks.begin() + std::ptrdiff_t(i), cell_key(n[0], n[1], n[2]));
      if (it == blocks.begin() + std::ptrdiff_t(i) || *it != cell_key(n[0], n[1], n[2])) continue;
      ++present;
      const Quantized_motion& m = motion[std::size_t(it - blocks.begin())];
      if (m) neighbours.push_back(*m);
    }
    const unsigned context = present * (present + 1) / 2 + unsigned(neighbours.size());
    if (!coder.code(motion[i].has_value(), flag[context])) {
      motion[i].reset();
      continue;
    }
    std::array<std::int32_t, 3> v = motion[i] ? *motion[i] : std::array<std::int32_t, 3>{{0, 0, 0}};
    for (int a = 0; a < 3; ++a) {
      std::vector<std::int32_t> c;
      for (const auto& n : neighbours) c.push_back(n[a]);
      std::sort(c.begin(), c.end());
      const std::int64_t predicted =
          c.empty() ? 0 : c.size() == 2 ? (std::int64_t(c[0]) + c[1]) >> 1 : c[c.size() / 2];
      const std::int64_t value =
          predicted + code_integer(coder, std::int32_t(v[a] - predicted), component[a][neighbours.size()]);
      if (value > limit || value < -limit) throw Corrupt_stream("a motion vector exceeds the grid");
      v[a] = std::int32_t(value);
    }
    motion[i] = v;
  }
}

}  // namespace internal

/// The motion section of the blocks `blocks` (sorted keys).
inline std::vector<std::uint8_t> encode_motion(const std::vector<Cell_key>& blocks,
                                               std::vector<Quantized_motion> motion, std::int32_t limit) {
  Bit_encoder coder;
  internal::code_motion(coder, blocks, motion, limit);
  return coder.coder.finish();
}

inline std::vector<Quantized_motion> decode_motion(const std::vector<std::uint8_t>& bytes,
                                                   const std::vector<Cell_key>& blocks, std::int32_t limit) {
  std::vector<Quantized_motion> motion(blocks.size());
  Bit_decoder coder{Range_decoder(bytes.data(), bytes.size())};
  internal::code_motion(coder, blocks, motion, limit);
  return motion;
}

}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
