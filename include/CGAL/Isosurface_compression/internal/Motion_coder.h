// SPDX-License-Identifier: LGPL-3.0-or-later
// Coding of the block motion field (the text's section 2.4.4, with variable block sizes).
//
// The unit blocks (edge b, the smallest block) holding vertices are known to the decoder from
// the connectivity; they are grouped into macroblocks of edge B = 2^L b, coded in raster order
// (z, y, x). Each macroblock is an octree over its unit blocks, visited depth first with the
// children in x, y, z bit order; a node holding more than one unit block codes a split flag in
// a context of its depth and of how many of its origin's -x, -y, -z neighbouring units (already
// coded) lie in smaller leaves (4 L contexts). A leaf codes one motion for all its units: a
// motion bit (1 = a vector, 0 = a no-motion block, coded statically), in a context of how many
// of the origin's coded -x, -y, -z neighbours hold the surface and how many of those have
// motion (10 contexts); then the vector, each component uniformly quantized with the motion
// step, q_a = round(T_a / step), and coded as its difference to the median (three neighbours),
// the rounded-down mean (two) or the value (one) of the neighbours' components, with
// code_integer() in a context set per component and number of neighbours with motion. With
// L = 0 (B = b) there are no split flags: one vector per fixed-size block. Depth-first order
// codes the -x, -y, -z neighbours of a leaf's origin before the leaf.
// A B-frame's leaf codes that for each of its two references in turn (its mode: static,
// forward, backward or bidirectional), the second reference's motion bit in contexts of its
// own (and of the first one's bit: 20 contexts), its components predicted from the
// neighbours' vectors to the same reference in context sets of their own; a P-frame's
// coding is the first reference's alone.
// Affine leaves: after its vectors, a leaf of two unit blocks or more codes, per reference it
// has a vector for, an affine bit (a context per reference and level) and, if set, the
// matrix's nine entries, each in a context set per reference and entry, predicted by 0.
#ifndef CGAL_ISOSURFACE_COMPRESSION_INTERNAL_MOTION_CODER_H
#define CGAL_ISOSURFACE_COMPRESSION_INTERNAL_MOTION_CODER_H

#include <CGAL/Isosurface_compression/internal/Binary_arithmetic_coder.h>
#include <CGAL/Isosurface_compression/internal/Geometry_coder.h>
#include <CGAL/Isosurface_compression/Sign_octree.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {
namespace internal {

/// A quantized motion vector (units: the motion step); none for a no-motion block.
using Quantized_motion = std::optional<std::array<std::int32_t, 3>>;

/// A block's motion towards each reference: a P-frame's (the second is none) or a B-frame's
/// previous and next reference frame. Neither: a static block.
using Block_vectors = std::array<Quantized_motion, 2>;

/// A leaf's affine part towards one reference (units: the motion step over the leaf's edge B,
/// so that the displacement it adds at the leaf's faces is in half motion steps): the leaf
/// moves the point x by T + G (x - c), c its centre, T its vector, G_ij = g[3 i + j]
/// motion_step / B. None: a translation.
using Quantized_gradient = std::optional<std::array<std::int32_t, 9>>;

/// A leaf's affine parts towards each reference, as Block_vectors.
using Block_affine_parts = std::array<Quantized_gradient, 2>;

/// The affine parts of a P- or B-frame's leaves, by unit block (the units of a leaf share
/// theirs), and the leaves' levels (edge 2^level unit blocks), which place their centres.
struct Block_gradients {
  std::vector<Block_affine_parts> gradient;
  std::vector<std::uint8_t> leaf_level;
  unsigned unit_size = 4;
  double motion_step = 1.0 / 64;

  bool empty() const { return gradient.empty(); }
  /// The affine motion towards reference r of unit i (origin `unit`, in units) with leaf
  /// vector T; none for a translation.
  std::optional<Affine_motion> affine(std::size_t i, unsigned r, const std::array<std::uint32_t, 3>& unit,
                                      const Vec3& T) const {
    if (gradient.empty() || !gradient[i][r]) return std::nullopt;
    const unsigned level = leaf_level[i];
    const double edge = double(unit_size << level), scale = motion_step / edge;
    Affine_motion out;
    out.translation = T;
    for (int a = 0; a < 3; ++a) out.centre[a] = double((unit[a] >> level) << level) * unit_size + 0.5 * edge;
    for (int k = 0; k < 9; ++k) out.matrix[k] = scale * (*gradient[i][r])[k];
    return out;
  }
};

/// Codes (encoder) or decodes (decoder) `motion[i]` and `leaf_level[i]` (its leaf's edge is
/// 2^leaf_level[i] unit blocks) of the unit block `units[i]` (sorted keys), in macroblocks of
/// 2^split_levels units, with `references` (1: P-frame, 2: B-frame) vectors per block. The
/// encoder's leaf levels must describe an octree partition whose leaves have one motion each;
/// they are rewritten to the coded (canonical) ones. Decoded components beyond `limit` in
/// magnitude throw Corrupt_stream. `gradient`: the leaves' affine parts by unit (the encoder's
/// rewritten to the coded ones; empty: every leaf a translation).
template <class Coder>
void code_motion(Coder& coder, const std::vector<Cell_key>& units, unsigned split_levels, unsigned references,
                 std::vector<Block_vectors>& motion, std::vector<std::uint8_t>& leaf_level, std::int32_t limit,
                 std::vector<Block_affine_parts>& gradient) {
  std::array<std::array<Adaptive_bit_model, 20>, 2> flag;
  std::array<std::vector<Adaptive_bit_model>, 2> affine_flag{
      {std::vector<Adaptive_bit_model>(split_levels + 1), std::vector<Adaptive_bit_model>(split_levels + 1)}};
  std::array<std::array<Integer_models, 9>, 2> affine_component;
  gradient.resize(units.size());
  std::array<std::array<std::array<Integer_models, 4>, 3>, 2> component;
  std::vector<std::array<Adaptive_bit_model, 4>> split(split_levels);
  std::vector<bool> coded(units.size(), false);
  auto find = [&](const std::array<std::uint32_t, 3>& u) -> std::ptrdiff_t {
    const Cell_key k = cell_key(u[0], u[1], u[2]);
    const auto it = std::lower_bound(units.begin(), units.end(), k);
    return it != units.end() && *it == k ? it - units.begin() : -1;
  };
  // The coded -x, -y, -z neighbours of unit o.
  auto neighbours_of = [&](const std::array<std::uint32_t, 3>& o) {
    std::vector<std::size_t> out;
    for (int a = 0; a < 3; ++a) {
      if (o[a] == 0) continue;
      auto n = o;
      --n[a];
      const std::ptrdiff_t i = find(n);
      if (i >= 0 && coded[std::size_t(i)]) out.push_back(std::size_t(i));
    }
    return out;
  };
  auto code_leaf = [&](const std::array<std::uint32_t, 3>& o, unsigned level, const std::vector<std::size_t>& list) {
    const std::vector<std::size_t> present = neighbours_of(o);
    Block_vectors value;
    for (unsigned r = 0; r < references; ++r) {
      std::vector<std::array<std::int32_t, 3>> moving;
      for (std::size_t i : present)
        if (motion[i][r]) moving.push_back(*motion[i][r]);
      const unsigned context = unsigned(present.size() * (present.size() + 1) / 2 + moving.size() +
                                        (r > 0 && value[0] ? 10 : 0));
      const Quantized_motion& m = motion[list.front()][r];
      if (!coder.code(m.has_value(), flag[r][context])) continue;
      std::array<std::int32_t, 3> v = m ? *m : std::array<std::int32_t, 3>{{0, 0, 0}};
      for (int a = 0; a < 3; ++a) {
        std::vector<std::int32_t> c;
        for (const auto& n : moving) c.push_back(n[a]);
        std::sort(c.begin(), c.end());
        const std::int64_t predicted =
            c.empty() ? 0 : c.size() == 2 ? (std::int64_t(c[0]) + c[1]) >> 1 : c[c.size() / 2];
        const std::int64_t decoded =
            predicted + code_integer(coder, std::int32_t(v[a] - predicted), component[r][a][moving.size()]);
        if (decoded > limit || decoded < -limit) throw Corrupt_stream("a motion vector exceeds the grid");
        v[a] = std::int32_t(decoded);
      }
      value[r] = v;
    }
    Block_affine_parts g;
    for (unsigned r = 0; r < references && level > 0; ++r) {
      if (!value[r]) continue;
      const Quantized_gradient& e = gradient[list.front()][r];
      if (!coder.code(e.has_value(), affine_flag[r][level])) continue;
      std::array<std::int32_t, 9> c{};
      for (int k = 0; k < 9; ++k) {
        c[k] = code_integer(coder, e ? (*e)[k] : 0, affine_component[r][k]);
        if (c[k] > limit || c[k] < -limit) throw Corrupt_stream("an affine motion component exceeds the grid");
      }
      g[r] = c;
    }
    for (std::size_t i : list) {
      gradient[i] = g;
      motion[i] = value;
      leaf_level[i] = std::uint8_t(level);
      coded[i] = true;
    }
  };
  // Node of edge 2^level units at unit origin o holding the units `list` (non-empty).
  auto code_node = [&](auto& self, const std::array<std::uint32_t, 3>& o, unsigned level,
                       const std::vector<std::size_t>& list) -> void {
    bool divided = false;
    if (level > 0 && list.size() > 1) {
      unsigned finer = 0;
      for (std::size_t i : neighbours_of(o)) finer += leaf_level[i] < level;
      divided = std::any_of(list.begin(), list.end(), [&](std::size_t i) { return leaf_level[i] < level; });
      divided = coder.code(divided, split[level - 1][finer]);
    }
    if (!divided) return code_leaf(o, level, list);
    std::array<std::vector<std::size_t>, 8> children;
    for (std::size_t i : list) {
      const auto u = cell_origin(units[i]);
      unsigned c = 0;
      for (int a = 0; a < 3; ++a) c |= ((u[a] - o[a]) >> (level - 1) & 1u) << a;
      children[c].push_back(i);
    }
    for (unsigned c = 0; c < 8; ++c) {
      if (children[c].empty()) continue;
      auto child = o;
      for (int a = 0; a < 3; ++a) child[a] += ((c >> a) & 1u) << (level - 1);
      self(self, child, level - 1, children[c]);
    }
  };
  std::map<Cell_key, std::vector<std::size_t>> macroblocks;  // raster order
  for (std::size_t i = 0; i < units.size(); ++i) {
    const auto u = cell_origin(units[i]);
    macroblocks[cell_key(u[0] >> split_levels, u[1] >> split_levels, u[2] >> split_levels)].push_back(i);
  }
  for (const auto& [key, list] : macroblocks) {
    auto o = cell_origin(key);
    for (auto& c : o) c <<= split_levels;
    code_node(code_node, o, split_levels, list);
  }
}

/// The motion section of the unit blocks `units` (sorted keys) in macroblocks of
/// 2^split_levels units, each unit's leaf edge 2^leaf_level units, `references` vectors each.
/// `gradients`: the leaves' affine parts by unit, none = translations; rewritten to the coded
/// ones, with the coded leaf levels.
inline std::vector<std::uint8_t> encode_motion(const std::vector<Cell_key>& units, unsigned split_levels,
                                               unsigned references, std::vector<Block_vectors> motion,
                                               std::vector<std::uint8_t> leaf_level, std::int32_t limit,
                                               Block_gradients* gradients = nullptr) {
  Bit_encoder coder;
  std::vector<Block_affine_parts> translations;  // without `gradients`: every leaf a translation
  code_motion(coder, units, split_levels, references, motion, leaf_level, limit,
              gradients ? gradients->gradient : translations);
  if (gradients) gradients->leaf_level = leaf_level;
  return coder.coder.finish();
}

/// The motion of the units; the affine parts and leaf levels go to `gradients`.
inline std::vector<Block_vectors> decode_motion(const std::vector<std::uint8_t>& bytes,
                                                const std::vector<Cell_key>& units, unsigned split_levels,
                                                unsigned references, std::int32_t limit,
                                                Block_gradients* gradients = nullptr) {
  std::vector<Block_vectors> motion(units.size());
  std::vector<std::uint8_t> leaf_level(units.size(), 0);
  Bit_decoder coder{Range_decoder(bytes.data(), bytes.size())};
  std::vector<Block_affine_parts> gradient;
  code_motion(coder, units, split_levels, references, motion, leaf_level, limit, gradient);
  if (gradients) {
    gradients->gradient = std::move(gradient);
    gradients->leaf_level = std::move(leaf_level);
  }
  return motion;
}

}  // namespace internal
}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
