// SPDX-License-Identifier: LGPL-3.0-or-later
// Connectivity coding: the sign grid's octree, breadth-first (Lee, Desbrun, Schroeder 2003).
//
// The 8 root corners are coded first. Then, level by level (l = 0 .. n-1), for every split
// cell of edge s in breadth-first order, the points of its 3x3x3 sub-grid of spacing s/2 not
// yet known are coded: the 12 edge midpoints, then the 6 face centres, then the centre. The
// context of a point is its kind, the number of inside points among its "coarse" neighbours
// (the 2, 4 or 8 cell corners it interpolates) and, for face and centre points, among its
// "fine" neighbours (the 4 edge midpoints of its face, the 6 face centres), plus whether the
// children are grid cells. A child of edge >= 2 whose 8 corners agree gets a leaf bit in a
// separate stream (context: level and sign): 1 = homogeneous leaf, whose whole box is then
// known to have that sign (so neighbours never send points on it), 0 = split further.
// Children whose corners differ are split (or, at edge 1, are the crossed grid cells).
// In a P- or B-frame, the points and leaf bits of the levels finer than a macroblock also have
// the motion-compensated predicted signs in their context (Sign_prediction.h, the context sets
// below); I-frames and coarser levels use the static contexts alone.
// Progressive: after levels 0..L-1 every lattice point of spacing 2^(n-L) is known, and the
// crossed cells of that spacing are the returned list, so dual contouring applies at any L.
#ifndef CGAL_ISOSURFACE_COMPRESSION_INTERNAL_CONNECTIVITY_CODER_H
#define CGAL_ISOSURFACE_COMPRESSION_INTERNAL_CONNECTIVITY_CODER_H

#include <CGAL/Isosurface_compression/Sign_octree.h>
#include <CGAL/Isosurface_compression/internal/Binary_arithmetic_coder.h>
#include <CGAL/Isosurface_compression/internal/Cell_tables.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {
namespace internal {

/// The two predictions of a lattice point's sign.
struct Predicted_sign {
  bool surface;  // by the previous surface's tangent plane at the displaced point
  bool lattice;  // the previous sign at the lattice point nearest to the displaced point
};

/// The motion of a block towards a P-frame's reference, or towards a B-frame's previous and
/// next reference (voxels; none: that reference is not used; neither: the first reference
/// unmoved).
struct Compensating_motion : std::array<std::optional<Vec3>, 2> {
  /// An affine block towards reference r: the motion at lattice point q is (*this)[r] +
  /// M (q - c), M (row by row) and c the first 9 and last 3 entries of affine[r].
  std::array<std::optional<std::array<double, 12>>, 2> affine;
  std::optional<Vec3> at(int r, const std::array<std::uint32_t, 3>& q) const {
    if (!affine[r] || !(*this)[r]) return (*this)[r];
    const auto& a = *affine[r];
    const Vec3 d{{q[0] - a[9], q[1] - a[10], q[2] - a[11]}};
    Vec3 T = *(*this)[r];
    for (int k = 0; k < 3; ++k) T[k] += a[3 * k] * d[0] + a[3 * k + 1] * d[1] + a[3 * k + 2] * d[2];
    return T;
  }
};

/// The predicted signs of a P- or B-frame's lattice points, in whose contexts its connectivity is
/// coded: what the coder asks of Motion_compensated_signs (Sign_prediction.h), an interface
/// so that static coding does not depend on the time-varying stages.
class Predicted_signs {
public:
  virtual ~Predicted_signs() = default;
  /// The first octree level whose points are predicted.
  virtual int first_level() const = 0;
  /// The motion of the block of the cell at `cell_origin`.
  virtual Compensating_motion motion_of(const std::array<std::uint32_t, 3>& cell_origin) const = 0;
  /// The two predicted signs (true = inside) of lattice point q in a block moved by `motion`.
  virtual Predicted_sign predict(const std::array<std::uint32_t, 3>& q, const Compensating_motion& motion) const = 0;
};

/// The two arithmetic-coded connectivity streams.
struct Connectivity_streams {
  std::vector<std::uint8_t> points, leaf_bits;
};

// A point of the 3x3x3 sub-grid, coordinates in {0,1,2}, with its context neighbours.
struct Subgrid_point {
  std::array<unsigned, 3> at;
  unsigned kind;  // 1 edge, 2 face, 3 centre (number of coordinates equal to 1)
  std::vector<std::array<unsigned, 3>> coarse, fine;
};

inline const std::vector<Subgrid_point>& subgrid_points() {
  static const std::vector<Subgrid_point> points = [] {
    std::vector<Subgrid_point> out;
    for (unsigned kind = 1; kind <= 3; ++kind)
      for (unsigned i = 0; i < 27; ++i) {
        const std::array<unsigned, 3> a{{i % 3, (i / 3) % 3, i / 9}};
        std::vector<unsigned> ones;
        for (unsigned k = 0; k < 3; ++k)
          if (a[k] == 1) ones.push_back(k);
        if (ones.size() != kind) continue;
        Subgrid_point p{a, kind, {}, {}};
        for (unsigned m = 0; m < (1u << kind); ++m) {
          auto c = a;
          for (unsigned b = 0; b < kind; ++b) c[ones[b]] = ((m >> b) & 1u) * 2;
          p.coarse.push_back(c);
        }
        if (kind >= 2)
          for (unsigned b = 0; b < kind; ++b)
            for (unsigned side = 0; side < 2; ++side) {
              auto c = a;
              c[ones[b]] = side * 2;
              p.fine.push_back(c);
            }
        out.push_back(p);
      }
    return out;
  }();
  return points;
}

// Context of a point: 0 without sign prediction (I-frames, coarse levels), else
//   1 + surface prediction + 2 * lattice prediction + 4 * (the surface predictions of its
//   coarse neighbours all match their decoded signs)
// (Sign_prediction.h: with sub-voxel motion the surface one is right, with the noise-level
// motion of real volumes the lattice one). Of a leaf bit of a child whose corners are all
// `sign`: 1 + (centre surface prediction == sign) + 2 * (centre lattice prediction == sign)
//   + 4 * (the corners' surface predictions are all `sign`).
// (Separate contexts for no-motion blocks, predicted unmoved, cost 4% more connectivity on
// the real sequences, gained 3% on a moving blob.)
constexpr unsigned prediction_contexts = 9;

struct Connectivity_models {
  explicit Connectivity_models(int depth) : leaf(2 * prediction_contexts * std::size_t(depth + 1)) {}
  Adaptive_bit_model root;
  // [prediction][children are grid cells][context]: edges 3, faces 5x5, centres 9x7.
  Adaptive_bit_model edge[prediction_contexts][2][3], face[prediction_contexts][2][25],
      centre[prediction_contexts][2][63];
  std::vector<Adaptive_bit_model> leaf;  // [level][sign][prediction]

  Adaptive_bit_model& point(unsigned prediction, bool finest, unsigned kind, unsigned coarse, unsigned fine) {
    if (kind == 1) return edge[prediction][finest][coarse];
    if (kind == 2) return face[prediction][finest][coarse * 5 + fine];
    return centre[prediction][finest][coarse * 7 + fine];
  }
  Adaptive_bit_model& leaf_bit(int level, bool sign, unsigned prediction) {
    return leaf[(2 * std::size_t(level) + sign) * prediction_contexts + prediction];
  }
};

/// The traversal shared by encoder and decoder. `signs` holds the true signs (encoder) or
/// receives them (decoder); `known` marks the points both sides know. is_leaf(level, key) is
/// the encoder's answer for a child with agreeing corners (ignored by a decoder). Returns the
/// cells of level `levels` that are crossed or split. Every split cell holds a crossed grid
/// cell, so no level has more than `max_cells` (the vertex count) cells in a valid stream.
/// predictions(level, cells) is called before each level with its cells and returns the sign
/// prediction for the level's points (nullptr: none).
template <class Coder, class Leaf_oracle, class Prediction_source>
std::vector<Cell_key> traverse_octree(Sign_grid& signs, Sign_grid& known, int levels,
                                      Coder& points, Coder& leaves, Leaf_oracle&& is_leaf,
                                      std::size_t max_cells, Prediction_source&& predictions) {
  const int n = signs.exponent();
  Connectivity_models models(n);
  const std::uint32_t root_size = std::uint32_t(1) << n;
  for (unsigned c = 0; c < 8; ++c) {
    const std::uint32_t x = (c & 1) * root_size, y = ((c >> 1) & 1) * root_size,
                        z = ((c >> 2) & 1) * root_size;
    signs.set(x, y, z, points.code(signs.get(x, y, z), models.root));
    known.set(x, y, z, true);
  }
  // A cell whose corners agree: a leaf bit decides whether it is filled or split.
  auto resolve = [&](int level, const std::array<std::uint32_t, 3>& o, std::uint32_t size,
                     std::vector<Cell_key>& next, auto&& leaf_context) {
    const unsigned config = cell_configuration(signs, o, size);
    const Cell_key key = cell_key(o[0], o[1], o[2]);
    if (config != 0 && config != 255) {
      next.push_back(key);
    } else if (size > 1) {
      const bool sign = config == 255;
      if (leaves.code(is_leaf(level, key), models.leaf_bit(level, sign, leaf_context(sign)))) {
        const std::array<std::uint32_t, 3> hi{{o[0] + size, o[1] + size, o[2] + size}};
        // Of the box, only its corners can have been coded (every earlier level has a spacing
        // of at least `size`), all with `sign`; the rest still holds the decoder's initial
        // outside (or the encoder's true signs): an outside leaf changes no sign.
        if (sign) signs.fill_box(o, hi, true);
        known.fill_box(o, hi, true);
      } else {
        next.push_back(key);
      }
    }
  };
  std::vector<Cell_key> cells;
  resolve(0, {{0, 0, 0}}, root_size, cells, [](bool) { return 0u; });
  const auto& sub = subgrid_points();
  for (int level = 0; level < levels; ++level) {
    const std::uint32_t half = std::uint32_t(1) << (n - level - 1);
    const bool finest = half == 1;
    const Predicted_signs* prediction = predictions(level, cells);
    std::vector<Cell_key> next;
    next.reserve(cells.size() * 4);
    for (Cell_key k : cells) {
      const auto o = cell_origin(k);
      auto at = [&](const std::array<unsigned, 3>& a) {
        return std::array<std::uint32_t, 3>{{o[0] + a[0] * half, o[1] + a[1] * half,
                                             o[2] + a[2] * half}};
      };
      const Compensating_motion motion = prediction ? prediction->motion_of(o) : Compensating_motion{};
      std::array<std::int8_t, 27> predicted;  // of the sub-grid points, -1: not yet computed
      predicted.fill(-1);
      auto predicted_sign = [&](const std::array<unsigned, 3>& a) {
        std::int8_t& p = predicted[a[0] + 3 * a[1] + 9 * a[2]];
        if (p < 0) {
          const Predicted_sign s = prediction->predict(at(a), motion);
          p = std::int8_t(s.surface + 2 * s.lattice);
        }
        return Predicted_sign{bool(p & 1), bool(p & 2)};
      };
      for (const Subgrid_point& p : sub) {
        const auto q = at(p.at);
        if (known.get(q[0], q[1], q[2])) continue;
        unsigned coarse = 0, fine = 0;
        bool neighbours_predicted = true;
        for (const auto& c : p.coarse) {
          const auto r = at(c);
          const bool inside = signs.get(r[0], r[1], r[2]);
          coarse += inside;
          if (prediction) neighbours_predicted = neighbours_predicted && predicted_sign(c).surface == inside;
        }
        for (const auto& c : p.fine) {
          const auto r = at(c);
          fine += signs.get(r[0], r[1], r[2]);
        }
        unsigned context = 0;
        if (prediction) {
          const Predicted_sign s = predicted_sign(p.at);
          context = 1 + s.surface + 2 * s.lattice + 4 * neighbours_predicted;
        }
        const bool v = points.code(signs.get(q[0], q[1], q[2]),
                                   models.point(context, finest, p.kind, coarse, fine));
        signs.set(q[0], q[1], q[2], v);
        known.set(q[0], q[1], q[2], true);
      }
      for (unsigned c = 0; c < 8; ++c) {
        const std::array<unsigned, 3> a{{c & 1, (c >> 1) & 1, (c >> 2) & 1}};
        const auto child = at(a);
        resolve(level + 1, child, half, next, [&](bool sign) {
          if (!prediction) return 0u;
          bool corners = true;
          for (unsigned d = 0; d < 8; ++d)
            corners = corners && predicted_sign({{a[0] + (d & 1), a[1] + ((d >> 1) & 1), a[2] + ((d >> 2) & 1)}}).surface == sign;
          const std::uint32_t h = half / 2;
          const Predicted_sign centre = prediction->predict({{child[0] + h, child[1] + h, child[2] + h}}, motion);
          return 1u + (centre.surface == sign) + 2 * (centre.lattice == sign) + 4 * corners;
        });
      }
    }
    if (next.size() > max_cells)
      throw Corrupt_stream("octree level " + std::to_string(level + 1) + " has more cells than the " +
                           std::to_string(max_cells) + " vertices the frame declares");
    cells.swap(next);
  }
  return cells;
}

/// Codes the octree of `signs` into two streams; returns the crossed grid cells in stream
/// order (the order of the vertices). With a `prediction` (P-frames), the points and leaf bits
/// of its first level and finer are coded in the contexts of the predicted signs.
inline std::vector<Cell_key> encode_connectivity(const Sign_grid& signs, const Sign_octree& tree,
                                                 Connectivity_streams& out,
                                                 const Predicted_signs* prediction = nullptr) {
  Sign_grid copy = signs, known(signs.exponent());
  Bit_encoder points, leaves;
  auto cells = traverse_octree(
      copy, known, tree.depth(), points, leaves,
      [&](int level, Cell_key k) { return !tree.is_heterogeneous(level, k); }, SIZE_MAX,
      [&](int level, const std::vector<Cell_key>&) {
        return prediction && level >= prediction->first_level() ? prediction : nullptr;
      });
  out.points = points.coder.finish();
  out.leaf_bits = leaves.coder.finish();
  return cells;
}

/// Result of decoding connectivity up to a level.
struct Decoded_connectivity {
  Sign_grid signs;             // exact at every lattice point of spacing 2^(n - level)
  int level = 0;
  std::vector<Cell_key> cells;  // crossed or split cells of that level, stream order
};

/// Decodes the octree of a (2^n+1)^3 grid from its streams, stopping after `level`
/// (0 .. n; n = full resolution). Throws Corrupt_stream on truncated streams and when a level
/// has more than `max_cells` cells (pass the frame's vertex count: this bounds the work).
/// A P-frame's connectivity coded with a prediction: predict(cells) is called with the cells
/// of level `first_predicted_level` (if the decode gets there) and returns the prediction
/// for that level and finer, which must live until the decode returns.
template <class Predict>
Decoded_connectivity decode_connectivity(const Connectivity_streams& in, int exponent, int level,
                                         std::size_t max_cells, int first_predicted_level, Predict&& predict) {
  Decoded_connectivity out;
  out.signs = Sign_grid(exponent);
  out.level = level;
  Sign_grid known(exponent);
  Bit_decoder points{Range_decoder(in.points.data(), in.points.size())};
  Bit_decoder leaves{Range_decoder(in.leaf_bits.data(), in.leaf_bits.size())};
  const Predicted_signs* prediction = nullptr;
  out.cells = traverse_octree(
      out.signs, known, level, points, leaves, [](int, Cell_key) { return false; }, max_cells,
      [&](int l, const std::vector<Cell_key>& cells) {
        if (l == first_predicted_level) prediction = predict(cells);
        return l >= first_predicted_level ? prediction : nullptr;
      });
  return out;
}

inline Decoded_connectivity decode_connectivity(const Connectivity_streams& in, int exponent,
                                                int level, std::size_t max_cells = SIZE_MAX) {
  return decode_connectivity(in, exponent, level, max_cells, exponent,
                             [](const std::vector<Cell_key>&) { return nullptr; });
}

}  // namespace internal
}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
