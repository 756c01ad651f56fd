// SPDX-License-Identifier: LGPL-3.0-or-later
// The cortical surfaces' repair: Deformable_shape_analysis::IO::repair_triangle_soup() on a
// `Surface` (faces oriented against their neighbours reversed, zero-area faces from coincident
// vertices given an area, the vertex indexing kept, what was repaired or tolerated reported).
#ifndef CGAL_CORTICAL_SURFACE_MATCHING_IO_REPAIR_SURFACE_H
#define CGAL_CORTICAL_SURFACE_MATCHING_IO_REPAIR_SURFACE_H

#include <CGAL/Cortical_surface_matching/IO/Cortical_data.h>
#include <CGAL/Deformable_shape_analysis/IO/repair_triangle_soup.h>

#include <cstddef>
#include <string>
#include <vector>

namespace CGAL {
namespace Cortical_surface_matching {
namespace IO {

using Deformable_shape_analysis::IO::Repair_options;
using Deformable_shape_analysis::IO::Repair_report;

/// Repairs `s` in place as `Deformable_shape_analysis::IO::repair_triangle_soup()` does (see
/// there and `Repair_options` for each step) and reports. Row i of `s.vertices` stays vertex i;
/// only a pinched vertex or an edge of more than two faces can append rows, listed in
/// `duplicated_vertices`.
/// Throws `Invalid_input` (message starting with `name`) on a NaN coordinate, a face out of
/// range, or, with `require_closed`, a surface that is open or not a manifold polygon mesh.
inline Repair_report repair_surface(Surface& s, const Repair_options& options = {},
                                    const std::string& name = "surface") {
  namespace dsa = Deformable_shape_analysis::IO;
  std::vector<dsa::Soup_point> points;
  points.reserve(s.number_of_vertices());
  for (Eigen::Index i = 0; i < s.vertices.rows(); ++i) points.emplace_back(s.vertices(i, 0), s.vertices(i, 1), s.vertices(i, 2));
  std::vector<dsa::Soup_triangle> faces;
  faces.reserve(s.number_of_faces());
  for (Eigen::Index f = 0; f < s.faces.rows(); ++f)  // a negative index becomes one out of range
    faces.push_back({{std::size_t(s.faces(f, 0)), std::size_t(s.faces(f, 1)), std::size_t(s.faces(f, 2))}});

  const Repair_report report = dsa::repair_triangle_soup(points, faces, options, name);

  s.vertices.resize(static_cast<Eigen::Index>(points.size()), 3);  // rows appended for duplicated vertices
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int c = 0; c < 3; ++c) s.vertices(static_cast<Eigen::Index>(i), c) = points[i][c];
  s.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int c = 0; c < 3; ++c) s.faces(static_cast<Eigen::Index>(f), c) = static_cast<int>(faces[f][c]);
  return report;
}

}  // namespace IO
}  // namespace Cortical_surface_matching
}  // namespace CGAL

#endif
