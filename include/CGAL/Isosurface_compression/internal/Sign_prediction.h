// SPDX-License-Identifier: LGPL-3.0-or-later
// Motion-compensated sign prediction, the contexts of a P-frame's connectivity.
//
// A lattice point q of the new frame, coded inside a cell of the macroblock with motion T
// (q + T lies where q's surface was in the previous frame, Motion_estimation.h), gets two
// predictions of its sign, both from y = q + T:
// - surface: inside iff n_v . (y - v) < 0, the tangent plane of the previous decoded vertex v
//   nearest to y among those of the 8 cells around the lattice point nearest to y (the
//   motion-compensated distance of Vertex_prediction.h); right for true sub-voxel motion,
//   which the nearest lattice point rounds away;
// - lattice: the previous sign at the lattice point nearest to y; exact where the volume
//   barely changed and the motion is registration noise (real volumes), where the tangent
//   planes of quantized vertices are not.
// With no previous vertex there (y is at least half a cell from the previous surface) both
// are the lattice one. (The 27 cells around y give the same bytes on the generated sequences,
// 1% more on the real ones, and more than double what the prediction adds to the decoding
// time: +48% instead of +21% on the moving blobs at 129^3.)
// In an affine block (internal/Motion_coder.h; a B-frame's towards either reference) T is the
// map's value at q.
// A block without motion vector is predicted by the previous frame unmoved (the previous
// sign at q), which is what an isovalue sweep or a slowly evolving volume needs (predicting
// nothing there costs 12-27% more connectivity on them).
// Measured (27 cells) on 5-frame sequences at 129^3 and the real ones, P-frame connectivity
// bytes with static coding / surface only / lattice only / both: moving blobs
// 2657 / 1384 / 2368 / 1409, pcasl MRI 5858 / 3427 / 2415 / 2452, head isovalue sweep
// 9783 / 5773 / 4011 / 4105.
// The motion is known once the blocks are: they are the blocks holding vertices, and the cells
// of octree level first_level() (edge s = the largest power of two dividing the block size,
// so that each cell lies in one block) still to be split are exactly the cells of those blocks.
// So the decoder decodes the connectivity down to that level, then the motion vectors, then
// the finer levels with the predicted signs as contexts. Encoder and decoder compute the
// prediction from the previous decoded frame and the decoded motion only, with the same
// floating-point operations, so they agree bit for bit.
// A B-frame's bidirectional block averages the two references' motion-compensated distances
// (the surface prediction is the sign of the mean; a reference without a vertex near the
// displaced point counts as +-1/2 voxel by its lattice sign, as far as the search reaches),
// and the lattice prediction is the two lattice signs where they agree, else the surface one.
// A forward or backward block is predicted as a P-frame's from its one reference; a static
// block by the previous reference unmoved.
// Cost: 8 cell look-ups and a nearest-vertex search per predicted point and reference.
#ifndef CGAL_ISOSURFACE_COMPRESSION_INTERNAL_SIGN_PREDICTION_H
#define CGAL_ISOSURFACE_COMPRESSION_INTERNAL_SIGN_PREDICTION_H

#include <CGAL/Isosurface_compression/Reference_surface.h>
#include <CGAL/Isosurface_compression/internal/Connectivity_coder.h>
#include <CGAL/Isosurface_compression/internal/Motion_coder.h>
#include <CGAL/Isosurface_compression/internal/Motion_estimation.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {
namespace internal {

/// The predicted signs of a P- or B-frame's lattice points.
class Motion_compensated_signs : public Predicted_signs {
public:
  /// The references (a P-frame's previous one, or a B-frame's previous and next ones; the
  /// second null for a P-frame), `blocks` (sorted keys) and their decoded `motion`, in units of
  /// `motion_step`.
  Motion_compensated_signs(std::array<const Reference_surface*, 2> references, unsigned block_size,
                           double motion_step, std::vector<Cell_key> blocks, std::vector<Block_vectors> motion,
                           Block_gradients gradients = {})
      : references_(references), block_size_(block_size), motion_step_(motion_step), blocks_(std::move(blocks)),
        motion_(std::move(motion)), gradients_(std::move(gradients)) {}

  /// The first octree level whose points are predicted, for a grid of 2^exponent + 1 points.
  static int first_level(int exponent, unsigned block_size) {
    int log_edge = 0;
    while (block_size % (2u << log_edge) == 0) ++log_edge;
    return std::max(0, exponent - log_edge);
  }

  int first_level() const override { return first_level(references_[0]->signs().exponent(), block_size_); }

  /// The blocks of the cells of level first_level() (sorted keys).
  static std::vector<Cell_key> blocks_of_cells(const std::vector<Cell_key>& cells, unsigned block_size) {
    std::vector<Cell_key> blocks;
    for (Cell_key k : cells) blocks.push_back(block_of(cell_origin(k), block_size));
    std::sort(blocks.begin(), blocks.end());
    blocks.erase(std::unique(blocks.begin(), blocks.end()), blocks.end());
    return blocks;
  }

  /// The motion of the block of the cell at `cell_origin`, in voxels.
  Compensating_motion motion_of(const std::array<std::uint32_t, 3>& cell_origin_) const override {
    const Cell_key b = block_of(cell_origin_, block_size_);
    const auto it = std::lower_bound(blocks_.begin(), blocks_.end(), b);
    Compensating_motion out;
    if (it == blocks_.end() || *it != b) return out;
    const std::size_t i = std::size_t(it - blocks_.begin());
    for (int r = 0; r < 2; ++r)
      if (const Quantized_motion& m = motion_[i][r])
        out[r] = Vec3{{(*m)[0] * motion_step_, (*m)[1] * motion_step_, (*m)[2] * motion_step_}};
    for (unsigned r = 0; r < 2; ++r)
      if (out[r] && !gradients_.empty())
        if (const std::optional<Affine_motion> a = gradients_.affine(i, r, cell_origin(b), *out[r])) {
          std::array<double, 12> linear;
          std::copy(a->matrix.begin(), a->matrix.end(), linear.begin());
          std::copy(a->centre.begin(), a->centre.end(), linear.begin() + 9);
          out.affine[r] = linear;
        }
    return out;
  }

  /// The two predicted signs (true = inside) of lattice point q in a block moved by `motion`.
  Predicted_sign predict(const std::array<std::uint32_t, 3>& q, const Compensating_motion& motion) const override {
    if (!motion[0] && !motion[1]) {
      const bool s = references_[0]->signs().get(q[0], q[1], q[2]);
      return {s, s};
    }
    if (!motion[0] || !motion[1]) {
      const int r = motion[0] ? 0 : 1;
      const Reference_sign s = compensated(*references_[r], q, *motion.at(r, q));
      return {s.distance < 0, s.lattice};
    }
    const Reference_sign a = compensated(*references_[0], q, *motion.at(0, q));
    const Reference_sign b = compensated(*references_[1], q, *motion.at(1, q));
    const bool surface = a.distance + b.distance < 0;
    return {surface, a.lattice == b.lattice ? a.lattice : surface};
  }

private:
  struct Reference_sign {
    double distance;  // motion-compensated, voxels (+-1/2 by the lattice sign far from the surface)
    bool lattice;
  };

  /// The prediction of lattice point q from `reference` moved by T.
  static Reference_sign compensated(const Reference_surface& reference, const std::array<std::uint32_t, 3>& q,
                                    const Vec3& T) {
    const Sign_grid& previous = reference.signs();
    const Vec3 y{{q[0] + T[0], q[1] + T[1], q[2] + T[2]}};
    // The lattice point nearest y (|y| is far below 2^52: the motion is bounded by the grid).
    const std::array<std::int64_t, 3> c{
        {round_to_integer(y[0]), round_to_integer(y[1]), round_to_integer(y[2])}};
    const std::int64_t last = std::int64_t(previous.size()) - 1;
    auto lattice = [&](std::int64_t x) { return std::uint32_t(std::clamp<std::int64_t>(x, 0, last)); };
    const bool at_lattice = previous.get(lattice(c[0]), lattice(c[1]), lattice(c[2]));
    const auto& P = reference.surface().points;
    std::uint32_t nearest = 0;
    double best = std::numeric_limits<double>::infinity();
    reference.table().for_each_vertex_in_box<2>({{c[0] - 1, c[1] - 1, c[2] - 1}}, [&](std::uint32_t v) {
      const double d = squared_distance(y, P[v]);
      if (d < best) std::tie(best, nearest) = std::make_pair(d, v);
    });
    if (best == std::numeric_limits<double>::infinity()) return {at_lattice ? -0.5 : 0.5, at_lattice};
    return {dot(reference.normals()[nearest], minus(y, P[nearest])), at_lattice};
  }

  std::array<const Reference_surface*, 2> references_;
  unsigned block_size_;
  double motion_step_;
  std::vector<Cell_key> blocks_;
  std::vector<Block_vectors> motion_;
  Block_gradients gradients_;
};

}  // namespace internal
}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
