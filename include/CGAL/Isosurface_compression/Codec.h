// SPDX-License-Identifier: LGPL-3.0-or-later
// The static isosurface codec: a sequence of (volume, isovalue) frames to one stream and back.
//
// Each frame is coded as an I-frame (Lee, Desbrun, Schroeder 2003): sign grid -> octree
// (Sign_octree.h) -> connectivity streams (Connectivity_coder.h); dual-contouring vertices
// of the crossed grid cells (dual_contouring.h) -> local-frame residuals (Geometry_coder.h);
// all in the container of Stream.h. Decoding may stop after any octree level L: the surface
// of the sign grid at spacing 2^(n-L), vertices at their predicted positions; at L = n the
// coded geometry and triangulation flips are applied.
// Quantization: normal_step (lattice units, i.e. voxels) and tangential_step =
// tangential_factor * normal_step; or, with bits_per_vertex > 0, the normal step whose total
// rate (connectivity + geometry) is closest to that target, found by bisection on log(step).
#ifndef CGAL_ISOSURFACE_COMPRESSION_CODEC_H
#define CGAL_ISOSURFACE_COMPRESSION_CODEC_H

#include <CGAL/Isosurface_compression/Connectivity_coder.h>
#include <CGAL/Isosurface_compression/Geometry_coder.h>
#include <CGAL/Isosurface_compression/Sign_octree.h>
#include <CGAL/Isosurface_compression/Stream.h>
#include <CGAL/Isosurface_compression/dual_contouring.h>

#include <cmath>
#include <string>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {

struct Encoder_options {
  /// Quantization step of the normal residual component, in voxels.
  double normal_step = 1.0 / 32;
  /// Tangential step = tangential_factor * normal step (>= 1).
  double tangential_factor = 4;
  /// If > 0, the target bits per vertex (all sections); overrides normal_step.
  double bits_per_vertex = 0;
};

struct Frame_statistics {
  std::size_t vertices = 0;
  std::size_t point_bytes = 0, leaf_bytes = 0, geometry_bytes = 0, diagonal_bytes = 0;
  double normal_step = 0, tangential_step = 0;
  std::size_t connectivity_bytes() const { return point_bytes + leaf_bytes; }
  /// Vertex positions and the triangulation flips.
  std::size_t geometry_section_bytes() const { return geometry_bytes + diagonal_bytes; }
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
  std::vector<std::array<double, 3>> exact_positions, decoded_positions;
};

inline void check_options(const Encoder_options& o) {
  if (!(o.normal_step >= min_quantization_step && o.normal_step <= 1))
    throw Invalid_input("normal quantization step must be in [1e-6, 1] voxel");
  if (!(o.tangential_factor >= 1) || !(o.normal_step * o.tangential_factor <= 1))
    throw Invalid_input("tangential factor must be >= 1 and the tangential step <= 1 voxel");
  if (!(o.bits_per_vertex >= 0) || !std::isfinite(o.bits_per_vertex))
    throw Invalid_input("bits per vertex must be a finite number >= 0");
}

/// Codes one frame statically.
inline Encoded_frame encode_frame(const Signed_field& field, double isovalue,
                                  const Encoder_options& options) {
  check_options(options);
  Encoded_frame out;
  out.signs = field.sign_grid();
  const Sign_octree tree(out.signs);
  Connectivity_streams conn;
  const std::vector<Cell_key> cells = encode_connectivity(out.signs, tree, conn);
  out.exact_positions = qef_positions(field, out.signs, cells);
  auto code = [&](double normal_step, std::vector<std::uint8_t>& bytes) {
    const Quantization q{normal_step, std::min(1.0, normal_step * options.tangential_factor)};
    out.decoded_positions = out.exact_positions;
    bytes = encode_geometry(out.signs, cells, q, out.decoded_positions);
    return q;
  };
  std::vector<std::uint8_t> geometry;
  Quantization q;
  const std::size_t n = out.exact_positions.size();
  if (options.bits_per_vertex > 0 && n > 0) {
    const double target_bytes =
        options.bits_per_vertex * double(n) / 8 - double(conn.points.size() + conn.leaf_bits.size());
    const double lo0 = std::log(min_quantization_step), hi0 = std::log(1.0 / options.tangential_factor);
    double lo = lo0, hi = hi0;  // geometry bytes decrease as the step grows
    for (int it = 0; it < 30; ++it) {
      const double mid = 0.5 * (lo + hi);
      code(std::exp(mid), geometry);
      (double(geometry.size()) > target_bytes ? lo : hi) = mid;
    }
    q = code(std::exp(hi), geometry);
  } else {
    q = code(options.normal_step, geometry);
  }
  std::vector<std::uint8_t> diagonals = encode_diagonals(
      out.signs, cells, out.decoded_positions, exact_diagonals(out.signs, cells, out.exact_positions));
  out.record.isovalue = isovalue;
  out.record.normal_step = q.normal_step;
  out.record.tangential_step = q.tangential_step;
  out.record.vertex_count = std::uint32_t(n);
  out.statistics = {n, conn.points.size(), conn.leaf_bits.size(), geometry.size(),
                    diagonals.size(), q.normal_step, q.tangential_step};
  out.record.sections = {std::move(conn.points), std::move(conn.leaf_bits), std::move(geometry),
                         std::move(diagonals)};
  return out;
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
  if (frames.empty()) throw Invalid_input("no frame to encode");
  Stream_contents s;
  const Scalar_grid& first = *frames.front().volume;
  s.header.inside = inside;
  s.header.spacing = first.spacing;
  for (int k = 0; k < 3; ++k) s.header.dims[k] = std::uint32_t(first.dims[k]);
  Encoded_stream out;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Scalar_grid& v = *frames[i].volume;
    if (v.dims != first.dims)
      throw Invalid_input("frame " + std::to_string(i) + " has other dimensions than frame 0");
    const Signed_field field(v, frames[i].isovalue, inside);
    s.header.exponent = field.exponent();
    Encoded_frame f = encode_frame(field, frames[i].isovalue, options);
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

/// Decodes frame `record` of a stream with `header`, up to octree level `level` (-1 = all).
inline Decoded_frame decode_frame(const Stream_header& header, const Frame_record& record,
                                  int level = -1) {
  const int n = header.exponent;
  if (level < 0) level = n;
  if (level > n)
    throw Invalid_input("level " + std::to_string(level) + " exceeds the octree depth " +
                        std::to_string(n));
  Decoded_frame out;
  out.isovalue = record.isovalue;
  out.connectivity =
      decode_connectivity(Connectivity_streams{record.sections[0], record.sections[1]}, n,
                          level, record.vertex_count);
  const Sign_grid& g = out.connectivity.signs;
  const std::uint32_t size = std::uint32_t(1) << (n - level);
  std::vector<Cell_key> crossed;
  for (Cell_key k : out.connectivity.cells) {
    const unsigned c = cell_configuration(g, cell_origin(k), size);
    if (c != 0 && c != 255) crossed.push_back(k);
  }
  if (level == n) {
    if (internal::vertex_count(g, crossed, 1) != record.vertex_count)
      throw Corrupt_stream("vertex count does not match the connectivity");
    out.mesh = decode_surface(record.sections[3], g, crossed,
                              decode_geometry(record.sections[2], g, crossed,
                                              Quantization{record.normal_step, record.tangential_step}));
  } else {
    out.mesh = internal::contour_cells(g, crossed, size,
                                       internal::predicted_positions(g, crossed, size));
  }
  return out;
}

/// Decodes every frame of a stream to world-coordinate meshes.
inline std::vector<Triangle_soup> decode_isosurfaces(const std::vector<std::uint8_t>& bytes,
                                                     int level = -1) {
  const Stream_contents s = read_stream(bytes.data(), bytes.size());
  std::vector<Triangle_soup> out;
  for (const Frame_record& f : s.frames) {
    out.push_back(decode_frame(s.header, f, level).mesh);
    to_world(out.back(), s.header.spacing);
  }
  return out;
}

}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
