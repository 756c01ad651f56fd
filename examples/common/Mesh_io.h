// SPDX-License-Identifier: LGPL-3.0-or-later
// Reading and writing meshes in the tools, with errors that name the file.
#ifndef DEFORMABLE_SHAPES_MESH_IO_H
#define DEFORMABLE_SHAPES_MESH_IO_H

#include "Command_line.h"

#include <CGAL/Deformable_shape_analysis/IO/off_counts_problem.h>
#include <CGAL/Deformable_shape_analysis/IO/repair_triangle_soup.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace command_line {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Surface_mesh = CGAL::Surface_mesh<Kernel::Point_3>;

/// Reads any format of CGAL::IO::read_polygon_soup (OFF, OBJ, PLY, STL, ...) as a triangle mesh
/// whose vertex i is vertex i of the file (labels, landmarks and ground truth are per vertex),
/// repaired by Deformable_shape_analysis::IO::repair_triangle_soup(): faces oriented against
/// their neighbours reversed (each component keeps the orientation most of its faces have),
/// zero-area faces given an area by moving one vertex a thousandth of its edges, faces with a
/// repeated vertex removed; one "warning: FILE: ..." line on stderr per repair. Throws Bad_input
/// naming the file when it is missing, empty, unreadable, has no faces, a non-triangle face, a
/// non-finite coordinate, or what cannot be repaired without renumbering the vertices or that
/// the tools cannot use (an edge of more than two faces, a pinched vertex, a non-orientable
/// surface). Self-intersections are not counted here (match_meshes counts and reports them).
inline Surface_mesh read_mesh(const std::string& path) {
  namespace dsa = CGAL::Deformable_shape_analysis::IO;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Bad_input(path + ": no such file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (size == 0) throw Bad_input(path + ": the file is empty");
  {
    std::ifstream in(path);
    const std::string problem = dsa::off_counts_problem(in, size);
    if (!problem.empty()) throw Bad_input(path + ": " + problem);
  }
  std::vector<dsa::Soup_point> points;
  std::vector<std::vector<std::size_t>> polygons;
  bool ok = false;
  try {
    ok = CGAL::IO::read_polygon_soup(path, points, polygons);
  } catch (const std::exception& e) {
    throw Bad_input(path + ": cannot be read as a mesh (" + e.what() + ")");
  }
  if (!ok) throw Bad_input(path + ": cannot be read as a polygon mesh (unknown format or corrupt)");
  if (points.empty() || polygons.empty()) throw Bad_input(path + ": the mesh has no faces");
  std::vector<dsa::Soup_triangle> triangles(polygons.size());
  for (std::size_t f = 0; f < polygons.size(); ++f) {
    if (polygons[f].size() != 3)
      throw Bad_input(path + ": face " + std::to_string(f) + " has " + std::to_string(polygons[f].size()) +
                      " vertices; only triangle meshes are supported (triangulate it first, e.g. with "
                      "Polygon_mesh_processing::triangulate_faces)");
    triangles[f] = {{polygons[f][0], polygons[f][1], polygons[f][2]}};
  }
  polygons.clear();

  dsa::Repair_options options;
  options.orient_outward = false;            // a consistently oriented file keeps its faces as they are
  options.count_self_intersections = false;  // match_meshes counts them on the mesh; fairing and bending need not
  dsa::Repair_report report;
  try {
    report = dsa::repair_triangle_soup(points, triangles, options, path);
  } catch (const CGAL::Deformable_shape_analysis::Invalid_input& e) {
    throw Bad_input(e.what());
  }
  if (report.non_manifold_edges)
    throw Bad_input(path + ": " +
                    (report.non_manifold_edges == 1 ? std::string("an edge has")
                                                    : std::to_string(report.non_manifold_edges) + " edges have") +
                    " more than two faces (the first joins vertices " +
                    std::to_string(report.first_non_manifold_edge.first) + " and " +
                    std::to_string(report.first_non_manifold_edge.second) +
                    "): not a 2-manifold mesh, and separating them would renumber the vertices");
  if (!report.vertex_indexing_kept())
    throw Bad_input(path + ": vertex " + std::to_string(report.duplicated_vertices.front().second) +
                    " is pinched (its faces form several fans) or the surface is not orientable: orienting it "
                    "would duplicate vertices and renumber them");
  if (!report.polygon_mesh)
    throw Bad_input(path + ": its " + std::to_string(triangles.size()) +
                    " faces do not form an oriented 2-manifold mesh (a pinched vertex or faces oriented against "
                    "their neighbours)");
  if (report.zero_area_faces_left)
    throw Bad_input(path + ": " + std::to_string(report.zero_area_faces_left) +
                    " zero-area faces could not be given an area by moving a vertex");
  for (std::size_t m = 0; m < report.repair_messages; ++m) std::cerr << "warning: " << report.messages[m] << "\n";
  Surface_mesh mesh;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, triangles, mesh);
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
