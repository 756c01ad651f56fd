// SPDX-License-Identifier: LGPL-3.0-or-later
// Reading and writing meshes in the tools, with errors that name the file.
#ifndef DEFORMABLE_SHAPES_MESH_IO_H
#define DEFORMABLE_SHAPES_MESH_IO_H

#include "Command_line.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace command_line {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Surface_mesh = CGAL::Surface_mesh<Kernel::Point_3>;

/// Checks the counts of a text OFF file before CGAL's reader allocates for them: CGAL resizes
/// its arrays to the header's vertex and face counts and each face to its declared degree, so
/// a few bytes claiming 2e9 of either take minutes and gigabytes. Each vertex takes at least
/// 6 bytes ("0 0 0\n"), each face 8 ("3 0 1 2\n"); a face line declaring more vertices than the
/// mesh has and than it lists cannot be read. Other formats and binary OFF pass unchecked.
inline void check_off_counts(const std::string& path, std::uintmax_t file_size) {
  std::ifstream in(path);
  std::string line;
  std::size_t number = 0;
  // The next line with content (comments cut); false at the end. Vertex lines are only skipped.
  auto next_line = [&] {
    while (std::getline(in, line)) {
      ++number;
      line.erase(std::min(line.find('#'), line.size()));
      if (line.find_first_not_of(" \t\r") != std::string::npos) return true;
    }
    return false;
  };
  auto words = [&] {
    std::istringstream is(line);
    std::vector<std::string> w;
    for (std::string word; is >> word;) w.push_back(word);
    return w;
  };
  auto count = [](const std::string& w, unsigned long long& v) {
    const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    return ec == std::errc() && end == w.data() + w.size();
  };
  if (!next_line()) return;
  std::vector<std::string> header = words();
  if (header[0].size() < 3 || header[0].compare(header[0].size() - 3, 3, "OFF") != 0 ||
      line.find("BINARY") != std::string::npos)
    return;
  header.erase(header.begin());
  if (header.empty()) {
    if (!next_line()) return;
    header = words();
  }
  unsigned long long vertices = 0, faces = 0;
  if (header.size() < 2 || !count(header[0], vertices) || !count(header[1], faces)) return;  // CGAL refuses it
  if (vertices > file_size / 6 || faces > file_size / 8)
    throw Bad_input(path + ": the OFF header declares " + std::to_string(vertices) + " vertices and " +
                    std::to_string(faces) + " faces, more than its " + std::to_string(file_size) + " bytes can hold");
  for (unsigned long long v = 0; v < vertices; ++v)
    if (!next_line()) return;
  for (unsigned long long f = 0; f < faces && next_line(); ++f) {
    const std::size_t begin = line.find_first_not_of(" \t\r");
    const std::string first = line.substr(begin, line.find_first_of(" \t\r", begin) - begin);
    unsigned long long degree = 0;
    if (!count(first, degree)) return;
    if (degree > vertices && degree + 1 > words().size())
      throw Bad_input(path + ": line " + std::to_string(number) + ": face " + std::to_string(f) + " declares " +
                      std::to_string(degree) + " vertices (the mesh has " + std::to_string(vertices) +
                      ") and lists " + std::to_string(words().size() - 1));
  }
}

/// Reads any format of CGAL::IO::read_polygon_mesh (OFF, OBJ, PLY, STL, ...); throws Bad_input
/// naming the file when it is missing, empty or unreadable.
inline Surface_mesh read_mesh(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Bad_input(path + ": no such file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (size == 0) throw Bad_input(path + ": the file is empty");
  check_off_counts(path, size);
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
