// SPDX-License-Identifier: LGPL-3.0-or-later
// niivue / Surf Ice .mz3 meshes (gzip-compressed or not), with their per-vertex layers.
#ifndef CGAL_CORTICAL_SURFACE_MATCHING_IO_MZ3_IO_H
#define CGAL_CORTICAL_SURFACE_MATCHING_IO_MZ3_IO_H

#include <CGAL/Cortical_surface_matching/IO/Cortical_data.h>
#include <CGAL/Cortical_surface_matching/IO/internal/File_bytes.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace CGAL {
namespace Cortical_surface_matching {
namespace IO {

/// The content of an .mz3 file.
struct Mz3_data {
  Surface surface;                          ///< empty when the file holds per-vertex data only
  std::vector<std::uint32_t> rgba;          ///< per-vertex colours (R in the low byte), if any
  std::vector<std::vector<double>> layers;  ///< per-vertex scalar layers, if any
};

inline bool is_mz3(const std::string& bytes) {
  return bytes.size() >= 2 && bytes[0] == 'M' && bytes[1] == 'Z';
}

/// Parses .mz3 bytes (decompressed). Header, little-endian, 16 bytes: uint16 magic 0x5A4D
/// ("MZ"), uint16 attributes (bit 0 faces, 1 vertices, 2 RGBA colours, 3 scalars, 4 scalars are
/// float64, bits 5-6 ambient-occlusion/lookup flags, ignored), uint32 face count m, uint32
/// vertex count n, uint32 bytes to skip. Then, in this order when present: m x 3 int32 faces,
/// n x 3 float32 vertices, n uint32 RGBA, then scalar layers of n float32 (float64 with bit 4)
/// each, as many as the remaining bytes hold. Throws `Io_error` on a wrong magic, attributes
/// above 127, truncation, or a face index out of range.
inline Mz3_data parse_mz3(const std::string& bytes, const std::string& path) {
  internal::Byte_reader in(bytes, path, false);
  if (!is_mz3(bytes)) in.fail("not an .mz3 file (magic \"MZ\" expected)");
  in.u16();
  const std::uint16_t attr = in.u16("attributes");
  const std::uint32_t nf = in.u32("face count"), nv = in.u32("vertex count"), skip = in.u32("skip");
  if (attr > 127) in.fail("unsupported .mz3 attributes " + std::to_string(attr) + " (a newer version?)");
  in.require(skip, 1, "skipped header bytes");
  in.seek(in.position() + skip);
  const bool has_faces = attr & 1, has_vertices = attr & 2, has_rgba = attr & 4,
             has_scalars = attr & 8, doubles = attr & 16;
  if (has_faces != has_vertices) in.fail("faces without vertices or vertices without faces");
  if (nv == 0) in.fail("the vertex count is 0");
  Mz3_data d;
  if (has_faces) {
    in.require(nf, 12, "faces");
    d.surface.faces.resize(nf, 3);
    for (std::uint32_t f = 0; f < nf; ++f)
      for (int c = 0; c < 3; ++c) d.surface.faces(f, c) = in.i32();
    in.require(nv, 12, "vertices");
    d.surface.vertices.resize(nv, 3);
    for (std::uint32_t i = 0; i < nv; ++i)
      for (int c = 0; c < 3; ++c) d.surface.vertices(i, c) = in.f32();
    internal::check_surface(d.surface, path);
  }
  if (has_rgba) {
    in.require(nv, 4, "colours");
    d.rgba.resize(nv);
    for (auto& c : d.rgba) c = in.u32();
  }
  if (has_scalars) {
    const std::size_t width = doubles ? 8 : 4;
    if (in.remaining() % (std::size_t(nv) * width) != 0 || in.remaining() == 0)
      in.fail("the scalar section (" + std::to_string(in.remaining()) +
              " bytes) is not a whole number of layers of " + std::to_string(nv) + " values");
    while (!in.at_end()) {
      std::vector<double> layer(nv);
      for (double& v : layer) {
        if (doubles) {
          const std::uint64_t lo = in.u32(), hi = in.u32();
          const std::uint64_t u = lo | (hi << 32);
          std::memcpy(&v, &u, 8);
        } else {
          v = in.f32();
        }
      }
      d.layers.push_back(std::move(layer));
    }
  }
  return d;
}

/// Reads an .mz3 file (gzip-compressed or not), see `parse_mz3()`.
inline Mz3_data read_mz3(const std::string& path) {
  return parse_mz3(internal::read_file_bytes(path), path);
}

/// Writes an .mz3 file (gzip-compressed: niivue's own writers compress): the surface, when
/// not empty, and the scalar layers as float32 (each must have one value per vertex).
inline void write_mz3(const std::string& path, const Mz3_data& d) {
  const std::size_t nv = d.surface.number_of_vertices() ? d.surface.number_of_vertices()
                         : d.layers.empty() ? 0 : d.layers.front().size();
  if (nv == 0) throw Io_error(path, "nothing to write");
  if (d.surface.number_of_vertices()) internal::check_surface(d.surface, path);
  for (const auto& l : d.layers)
    if (l.size() != nv) throw Io_error(path, "a scalar layer does not have one value per vertex");
  if (!d.rgba.empty() && d.rgba.size() != nv) throw Io_error(path, "the colours do not have one value per vertex");
  internal::Byte_writer out;
  out.big_endian = false;
  const bool mesh = d.surface.number_of_vertices() > 0;
  const std::uint16_t attr = (mesh ? 3 : 0) | (d.rgba.empty() ? 0 : 4) | (d.layers.empty() ? 0 : 8);
  out.u16(0x5A4D);
  out.u16(attr);
  out.u32(static_cast<std::uint32_t>(mesh ? d.surface.number_of_faces() : 0));
  out.u32(static_cast<std::uint32_t>(nv));
  out.u32(0);
  if (mesh) {
    for (Eigen::Index i = 0; i < d.surface.faces.size(); ++i) out.i32(d.surface.faces.data()[i]);
    for (Eigen::Index i = 0; i < d.surface.vertices.size(); ++i)
      out.f32(static_cast<float>(d.surface.vertices.data()[i]));
  }
  for (std::uint32_t c : d.rgba) out.u32(c);
  for (const auto& l : d.layers)
    for (double v : l) out.f32(static_cast<float>(v));
  internal::write_file_bytes(path, out.bytes);
}

/// The scalar layer `layer` of an .mz3 as integer labels (e.g. the onavg DK parcellation,
/// -1 = medial wall). Throws `Io_error` when a value is not an integer.
inline Labels mz3_layer_labels(const Mz3_data& d, const std::string& path, std::size_t layer = 0) {
  if (layer >= d.layers.size())
    throw Io_error(path, "the .mz3 file has no scalar layer " + std::to_string(layer));
  Labels labels;
  labels.values.reserve(d.layers[layer].size());
  for (double v : d.layers[layer]) {
    if (v != std::floor(v) || std::abs(v) > 2147483647.0)
      throw Io_error(path, "scalar layer " + std::to_string(layer) + " holds " + std::to_string(v) +
                               ", not an integer label");
    labels.values.push_back(static_cast<int>(v));
  }
  return labels;
}

}  // namespace IO
}  // namespace Cortical_surface_matching
}  // namespace CGAL

#endif
