// SPDX-License-Identifier: LGPL-3.0-or-later
// Reading and writing meshes in the tools, with errors that name the file.
#ifndef DEFORMABLE_SHAPES_MESH_IO_H
#define DEFORMABLE_SHAPES_MESH_IO_H

#include "Command_line.h"

#include <CGAL/Deformable_shape_analysis/IO/off_counts_problem.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace command_line {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Surface_mesh = CGAL::Surface_mesh<Kernel::Point_3>;

/// Reads any format of CGAL::IO::read_polygon_mesh (OFF, OBJ, PLY, STL, ...); throws Bad_input
/// naming the file when it is missing, empty or unreadable.
inline Surface_mesh read_mesh(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Bad_input(path + ": no such file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (size == 0) throw Bad_input(path + ": the file is empty");
  {
    std::ifstream in(path);
    const std::string problem = CGAL::Deformable_shape_analysis::IO::off_counts_problem(in, size);
    if (!problem.empty()) throw Bad_input(path + ": " + problem);
  }
  Surface_mesh mesh;
  bool ok = false;
  try {
    ok = CGAL::IO::read_polygon_mesh(path, mesh);
  } catch (const std::exception& e) {
    throw Bad_input(path + ": cannot be read as a mesh (" + e.what() + ")");
  }
  if (!ok) {
    // Tell a readable polygon soup that is no oriented 2-manifold from an unreadable file.
    std::vector<Kernel::Point_3> points;
    std::vector<std::vector<std::size_t>> polygons;
    bool soup = false;
    try {
      soup = CGAL::IO::read_polygon_soup(path, points, polygons) && !polygons.empty();
    } catch (const std::exception&) {
    }
    if (soup && !CGAL::Polygon_mesh_processing::is_polygon_soup_a_polygon_mesh(polygons))
      throw Bad_input(path + ": its " + std::to_string(polygons.size()) +
                      " faces do not form an oriented 2-manifold mesh (faces oriented against their "
                      "neighbours, an edge of more than two faces, or a pinched vertex)");
    throw Bad_input(path + ": cannot be read as a polygon mesh (unknown format or corrupt)");
  }
  if (num_vertices(mesh) == 0 || num_faces(mesh) == 0)
    throw Bad_input(path + ": the mesh has no faces");
  return mesh;
}

inline void write_mesh(const std::string& path, const Surface_mesh& mesh) {
  bool ok = false;
  try {
    ok = CGAL::IO::write_polygon_mesh(path, mesh, CGAL::parameters::stream_precision(17));
  } catch (const std::exception&) {
    ok = false;
  }
  if (!ok) throw Failure(path + ": cannot write the mesh (unknown extension or unwritable)");
}

}  // namespace command_line

#endif
