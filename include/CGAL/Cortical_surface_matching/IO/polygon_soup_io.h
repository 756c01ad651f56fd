// SPDX-License-Identifier: LGPL-3.0-or-later
// OFF, PLY and Wavefront OBJ triangle surfaces through CGAL's polygon-soup readers and
// writers (gzip-compressed files accepted), keeping the file's vertex order.
#ifndef CGAL_CORTICAL_SURFACE_MATCHING_IO_POLYGON_SOUP_IO_H
#define CGAL_CORTICAL_SURFACE_MATCHING_IO_POLYGON_SOUP_IO_H

#include <CGAL/Cortical_surface_matching/IO/Cortical_data.h>
#include <CGAL/Cortical_surface_matching/IO/internal/File_bytes.h>
#include <CGAL/Deformable_shape_analysis/IO/off_counts_problem.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/polygon_soup_io.h>

#include <sstream>
#include <string>
#include <vector>

namespace CGAL {
namespace Cortical_surface_matching {
namespace IO {

/// Parses an OFF, PLY (ASCII or binary) or Wavefront OBJ triangle soup held in `bytes`;
/// `extension` (".off", ".ply", ".obj") picks the format. CGAL's soup readers keep every vertex
/// (no merging), so row i is vertex i of the file. Throws `Io_error` when CGAL cannot read it
/// or a polygon is not a triangle.
inline Surface parse_polygon_soup(const std::string& bytes, const std::string& extension,
                                  const std::string& path) {
  using Point = Exact_predicates_inexact_constructions_kernel::Point_3;
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> polygons;
  std::istringstream in(bytes, std::ios::in | std::ios::binary);
  bool ok = false;
  try {
    if (extension == ".off") {
      const std::string problem = Deformable_shape_analysis::IO::off_counts_problem(in, bytes.size());
      if (!problem.empty()) throw Io_error(path, problem);
      in.clear();
      in.seekg(0);
      ok = CGAL::IO::read_OFF(in, points, polygons);
    }
    else if (extension == ".ply") ok = CGAL::IO::read_PLY(in, points, polygons);
    else if (extension == ".obj") ok = CGAL::IO::read_OBJ(in, points, polygons);
    else throw Io_error(path, "unknown surface format \"" + extension + "\" (OFF, PLY, OBJ, FreeSurfer, GIfTI, mz3, MNI obj are read)");
  } catch (const Io_error&) {
    throw;
  } catch (const std::exception& e) {
    throw Io_error(path, std::string("cannot be read as ") + extension + " (" + e.what() + ")");
  }
  if (!ok) throw Io_error(path, "cannot be read as " + extension + " (malformed or truncated)");
  Surface s;
  s.vertices.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int c = 0; c < 3; ++c) s.vertices(static_cast<Eigen::Index>(i), c) = points[i][c];
  s.faces.resize(static_cast<Eigen::Index>(polygons.size()), 3);
  for (std::size_t f = 0; f < polygons.size(); ++f) {
    if (polygons[f].size() != 3)
      throw Io_error(path, "polygon " + std::to_string(f) + " has " + std::to_string(polygons[f].size()) +
                               " vertices; only triangle surfaces are supported");
    for (int c = 0; c < 3; ++c) {
      if (polygons[f][c] >= points.size())
        throw Io_error(path, "polygon " + std::to_string(f) + " refers to a vertex out of range");
      s.faces(static_cast<Eigen::Index>(f), c) = static_cast<int>(polygons[f][c]);
    }
  }
  internal::check_surface(s, path);
  return s;
}

/// Reads an OFF, PLY or Wavefront OBJ triangle surface (by extension; ".gz" stripped first).
inline Surface read_polygon_soup_surface(const std::string& path) {
  return parse_polygon_soup(internal::read_file_bytes(path), internal::extension_without_gz(path), path);
}

/// Writes an OFF, PLY (binary) or OBJ surface by extension, 17 significant digits in the text
/// formats (exact round trip of doubles). Throws `Io_error`.
inline void write_polygon_soup_surface(const std::string& path, const Surface& s) {
  internal::check_surface(s, path);
  using Point = Exact_predicates_inexact_constructions_kernel::Point_3;
  std::vector<Point> points;
  points.reserve(s.number_of_vertices());
  for (Eigen::Index i = 0; i < s.vertices.rows(); ++i)
    points.emplace_back(s.vertices(i, 0), s.vertices(i, 1), s.vertices(i, 2));
  std::vector<std::array<std::size_t, 3>> triangles(s.number_of_faces());
  for (Eigen::Index f = 0; f < s.faces.rows(); ++f)
    for (int c = 0; c < 3; ++c) triangles[static_cast<std::size_t>(f)][c] = static_cast<std::size_t>(s.faces(f, c));
  const std::string e = internal::extension_without_gz(path);
  if (e != ".off" && e != ".ply" && e != ".obj")
    throw Io_error(path, "unknown extension \"" + e + "\" for a polygon soup (.off, .ply, .obj)");
  bool ok = false;
  try {
    std::ostringstream out(std::ios::out | std::ios::binary);
    if (e == ".off") ok = CGAL::IO::write_OFF(out, points, triangles, CGAL::parameters::stream_precision(17));
    else if (e == ".ply") {
      CGAL::IO::set_binary_mode(out);
      ok = CGAL::IO::write_PLY(out, points, triangles, CGAL::parameters::use_binary_mode(true));
    } else ok = CGAL::IO::write_OBJ(out, points, triangles, CGAL::parameters::stream_precision(17));
    if (ok) internal::write_file_bytes(path, out.str());
  } catch (const Io_error&) {
    throw;
  } catch (const std::exception& ex) {
    throw Io_error(path, std::string("cannot write (") + ex.what() + ")");
  }
  if (!ok) throw Io_error(path, "cannot write the surface");
}

}  // namespace IO
}  // namespace Cortical_surface_matching
}  // namespace CGAL

#endif
