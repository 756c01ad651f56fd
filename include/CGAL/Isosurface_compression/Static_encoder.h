// SPDX-License-Identifier: LGPL-3.0-or-later
// Static (I-frame) coding of one frame (Lee, Desbrun, Schroeder 2003): sign grid -> octree
// (Sign_octree.h) -> connectivity streams (internal/Connectivity_coder.h); dual-contouring
// vertices of the crossed grid cells (dual_contouring.h) -> local-frame residuals and
// triangulation flips (internal/Geometry_coder.h). Quantization: normal_step (voxels) and
// tangential_step = min(1, tangential_factor * normal_step); or, with bits_per_vertex > 0, the
// normal step whose total rate (connectivity + geometry) is closest to that target, found by
// bisection on log(step). The frame record goes into a stream with write_stream()
// (Stream.h); Static_decoder.h decodes it. Needs none of the time-varying stages.
#ifndef CGAL_ISOSURFACE_COMPRESSION_STATIC_ENCODER_H
#define CGAL_ISOSURFACE_COMPRESSION_STATIC_ENCODER_H

#include <CGAL/Isosurface_compression/Encoder_options.h>
#include <CGAL/Isosurface_compression/Frame_statistics.h>
#include <CGAL/Isosurface_compression/Sign_grid.h>
#include <CGAL/Isosurface_compression/Stream.h>
#include <CGAL/Isosurface_compression/internal/Frame_analysis.h>
#include <CGAL/Isosurface_compression/internal/Geometry_coder.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {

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

namespace internal {

/// The record and statistics both codings of an analysed frame start from.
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

/// The steps for `normal_step`: the tangential one is tangential_factor times it, at most 1.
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

}  // namespace internal

/// Codes one frame statically.
inline Encoded_frame encode_frame(const Signed_field& field, double isovalue, const Encoder_options& options) {
  check_options(options);
  return internal::encode_intra(internal::Frame_analysis(field), isovalue, options);
}

}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
