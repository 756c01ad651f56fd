// SPDX-License-Identifier: LGPL-3.0-or-later
// Decoding of a static (I-frame) frame, progressive: the connectivity streams give the sign
// grid level by level (internal/Connectivity_coder.h); decoding may stop after any octree
// level L, giving the surface of the sign grid at spacing 2^(n-L) with its vertices at their
// predicted positions (internal::predicted_positions()); at L = n the coded vertices
// (internal/Geometry_coder.h) are contoured with the triangulation flips applied, which
// gives exactly the encoder's triangles. The steps after the connectivity are shared with
// P-frames (internal/Predicted_coding.h). Needs none of the time-varying stages.
#ifndef CGAL_ISOSURFACE_COMPRESSION_STATIC_DECODER_H
#define CGAL_ISOSURFACE_COMPRESSION_STATIC_DECODER_H

#include <CGAL/Isosurface_compression/Errors.h>
#include <CGAL/Isosurface_compression/Stream.h>
#include <CGAL/Isosurface_compression/internal/Connectivity_coder.h>
#include <CGAL/Isosurface_compression/internal/Contouring.h>
#include <CGAL/Isosurface_compression/internal/Geometry_coder.h>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {

/// One decoded frame: the surface in lattice units (to_world() maps it) and its sign grid.
struct Decoded_frame {
  double isovalue = 0;
  internal::Decoded_connectivity connectivity;
  Triangle_soup mesh;
};

namespace internal {

/// The octree level a decode of a grid of 2^exponent + 1 points stops after (-1: all).
inline int checked_level(int exponent, int level) {
  if (level < 0) return exponent;
  if (level > exponent)
    throw Invalid_input("level " + std::to_string(level) + " exceeds the octree depth " +
                        std::to_string(exponent));
  return level;
}

/// Completes the decode of a frame whose connectivity `out.connectivity` is decoded: below
/// full resolution the progressive surface; at full resolution the vertices
/// `decode_positions(neighbourhoods, crossed_cells, quantization)` contoured with the
/// triangulation flips `flips`. Hands the frame's Cell_vertices (built once for the
/// contouring) to `cells` if given, for the next frame's Reference_surface.
template <class Decode_positions>
void decode_surface(const Frame_record& record, int exponent, const std::vector<std::uint8_t>& flips,
                    Decode_positions&& decode_positions, std::optional<Cell_vertices>* cells, Decoded_frame& out) {
  const Sign_grid& g = out.connectivity.signs;
  const int level = out.connectivity.level;
  const std::uint32_t size = std::uint32_t(1) << (exponent - level);
  std::vector<Cell_key> crossed;
  for (Cell_key k : out.connectivity.cells) {
    const unsigned c = cell_configuration(g, cell_origin(k), size);
    if (c != 0 && c != 255) crossed.push_back(k);
  }
  if (level < exponent) {
    out.mesh = contour_cells(g, crossed, size, predicted_positions(g, crossed, size));
    return;
  }
  Cell_vertices index(g, crossed);
  if (index.vertex_count() != record.vertex_count)
    throw Corrupt_stream("vertex count does not match the connectivity");
  Vertex_neighbourhoods neighbourhoods(std::move(index), crossed);
  std::vector<Vec3> positions =
      decode_positions(neighbourhoods, crossed, Quantization{record.normal_step, record.tangential_step});
  Bit_decoder coder{Range_decoder(flips.data(), flips.size())};
  Diagonal_split<Bit_decoder> split{coder};
  out.mesh = contour_cells(neighbourhoods.index(), crossed, std::move(positions), split);
  if (cells) cells->emplace(neighbourhoods.take_index());
}

/// decode_static_frame(), handing the frame's Cell_vertices to `cells` as decode_surface().
inline Decoded_frame decode_intra(const Stream_header& header, const Frame_record& record, int level,
                                  std::optional<Cell_vertices>* cells) {
  const int n = header.exponent;
  Decoded_frame out;
  out.isovalue = record.isovalue;
  out.connectivity = decode_connectivity(Connectivity_streams{record.sections[0], record.sections[1]}, n,
                                         checked_level(n, level), record.vertex_count);
  decode_surface(record, n, record.sections[3],
                 [&](const Vertex_neighbourhoods& neighbourhoods, const std::vector<Cell_key>& crossed,
                     const Quantization& q) {
                   return decode_geometry(record.sections[2], out.connectivity.signs, crossed, neighbourhoods, q);
                 },
                 cells, out);
  return out;
}

}  // namespace internal

/// Decodes I-frame `record` of a stream with `header`, up to octree level `level` (-1 = all).
/// A P-frame is refused: it needs the previous frame (decode_frame(), Sequence_decoder).
inline Decoded_frame decode_static_frame(const Stream_header& header, const Frame_record& record, int level = -1) {
  if (record.type != Frame_type::intra)
    throw Invalid_input("a P-frame is decoded with its previous frame (decode_frame(), Sequence_decoder)");
  return internal::decode_intra(header, record, level, nullptr);
}

}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
