// SPDX-License-Identifier: LGPL-3.0-or-later
// Reading and writing meshes in the tools, with errors that name the file.
#ifndef DEFORMABLE_SHAPES_MESH_IO_H
#define DEFORMABLE_SHAPES_MESH_IO_H

#include "Command_line.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Surface_mesh.h>

#include <filesystem>
#include <string>

namespace command_line {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Surface_mesh = CGAL::Surface_mesh<Kernel::Point_3>;

/// Reads any format of CGAL::IO::read_polygon_mesh (OFF, OBJ, PLY, STL, ...); throws Bad_input
/// naming the file when it is missing, empty or unreadable.
inline Surface_mesh read_mesh(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Bad_input(path + ": no such file");
  if (std::filesystem::file_size(path, ec) == 0) throw Bad_input(path + ": the file is empty");
  Surface_mesh mesh;
  bool ok = false;
  try {
    ok = CGAL::IO::read_polygon_mesh(path, mesh);
  } catch (const std::exception& e) {
    throw Bad_input(path + ": cannot be read as a mesh (" + e.what() + ")");
  }
  if (!ok) throw Bad_input(path + ": cannot be read as a polygon mesh (unknown format or corrupt)");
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
