// SPDX-License-Identifier: LGPL-3.0-or-later
// MNI .obj polygon surfaces (ASCII; written by CIVET, read by BrainBrowser and MNI tools).
#ifndef CGAL_CORTICAL_SURFACE_MATCHING_IO_MNI_OBJ_IO_H
#define CGAL_CORTICAL_SURFACE_MATCHING_IO_MNI_OBJ_IO_H

#include <CGAL/Cortical_surface_matching/IO/Cortical_data.h>
#include <CGAL/Cortical_surface_matching/IO/internal/File_bytes.h>

#include <cctype>
#include <cmath>
#include <string>
#include <vector>

namespace CGAL {
namespace Cortical_surface_matching {
namespace IO {

/// Whether `bytes` look like an ASCII MNI .obj polygon file ("P" and five numbers).
inline bool is_mni_obj(const std::string& bytes) {
  std::size_t p = 0;
  while (p < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[p]))) ++p;
  return p + 1 < bytes.size() && bytes[p] == 'P' && std::isspace(static_cast<unsigned char>(bytes[p + 1]));
}

/// Keeps vertices [0, n) and the faces among them; throws `Invalid_input` when a face joins a
/// kept and a dropped vertex (e.g. n = 40962 keeps the left hemisphere of a CIVET surface
/// whose right hemisphere follows). Vertex indices are unchanged.
inline Surface first_vertices(const Surface& s, std::size_t n) {
  if (n == 0 || n > s.number_of_vertices())
    throw Surface_mesh_flows::Invalid_input("first_vertices: " + std::to_string(n) +
                                            " vertices asked of a surface of " +
                                            std::to_string(s.number_of_vertices()));
  Surface out;
  out.vertices = s.vertices.topRows(static_cast<Eigen::Index>(n));
  std::vector<Eigen::Index> kept;
  for (Eigen::Index f = 0; f < s.faces.rows(); ++f) {
    int inside = 0;
    for (int c = 0; c < 3; ++c) inside += static_cast<std::size_t>(s.faces(f, c)) < n;
    if (inside == 3) kept.push_back(f);
    else if (inside != 0)
      throw Surface_mesh_flows::Invalid_input("first_vertices: face " + std::to_string(f) +
                                              " joins vertices below and above " + std::to_string(n));
  }
  out.faces.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t k = 0; k < kept.size(); ++k) out.faces.row(static_cast<Eigen::Index>(k)) = s.faces.row(kept[k]);
  return out;
}

/// Parses an ASCII MNI .obj polygon object: "P" ambient diffuse specular shininess
/// transparency n, n points, n normals (ignored), the item count m, a colour flag (0: one
/// colour, 1: one per item, 2: one per vertex) and the colours (ignored), m end indices, then the
/// index list. Every item must be a triangle. The binary variant and line objects ("L") are not
/// supported. Throws `Io_error` naming the line on malformed input.
inline Surface parse_mni_obj(const std::string& bytes, const std::string& path) {
  if (!is_mni_obj(bytes))
    throw Io_error(path, "not an ASCII MNI .obj polygon file (it must start with \"P\"; binary and line objects are not supported)");
  internal::Text_tokens in(bytes, path);
  in.word();
  for (int k = 0; k < 5; ++k) in.number("surface property");
  const double n = in.number("point count");
  // Each point takes at least 6 characters ("0 0 0 "): bounds the allocation on hostile input.
  if (!(n > 0) || n != std::floor(n) || n * 6 > static_cast<double>(bytes.size()))
    in.fail("invalid point count " + std::to_string(n) + " for a file of " + std::to_string(bytes.size()) + " bytes");
  const auto nv = static_cast<Eigen::Index>(n);
  Surface s;
  s.vertices.resize(nv, 3);
  for (Eigen::Index i = 0; i < nv; ++i)
    for (int c = 0; c < 3; ++c) s.vertices(i, c) = in.number("point coordinate");
  for (Eigen::Index i = 0; i < 3 * nv; ++i) in.number("normal");
  const double m = in.number("item count");
  if (!(m > 0) || m != std::floor(m) || m * 6 > static_cast<double>(bytes.size()))
    in.fail("invalid item count " + std::to_string(m));
  const auto nf = static_cast<Eigen::Index>(m);
  const double flag = in.number("colour flag");
  const Eigen::Index colours = flag == 0 ? 1 : flag == 1 ? nf : flag == 2 ? nv : -1;
  if (colours < 0) in.fail("colour flag must be 0, 1 or 2");
  for (Eigen::Index i = 0; i < 4 * colours; ++i) in.number("colour");
  for (Eigen::Index f = 0; f < nf; ++f) {
    const double end = in.number("end index");
    if (end != 3.0 * (f + 1))
      in.fail("item " + std::to_string(f) + " is not a triangle (only triangle surfaces are supported)");
  }
  s.faces.resize(nf, 3);
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) {
      const double v = in.number("vertex index");
      if (!(v >= 0 && v < n) || v != std::floor(v))
        in.fail("vertex index " + std::to_string(v) + " out of range (" + std::to_string(nv) + " points)");
      s.faces(f, c) = static_cast<int>(v);
    }
  internal::check_surface(s, path);
  return s;
}

/// Reads an ASCII MNI .obj (gzip-compressed or not), see `parse_mni_obj()`.
inline Surface read_mni_obj(const std::string& path) {
  return parse_mni_obj(internal::read_file_bytes(path), path);
}

}  // namespace IO
}  // namespace Cortical_surface_matching
}  // namespace CGAL

#endif
