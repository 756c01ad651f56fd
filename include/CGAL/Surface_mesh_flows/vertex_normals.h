// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_VERTEX_NORMALS_H
#define CGAL_SURFACE_MESH_FLOWS_VERTEX_NORMALS_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>

namespace CGAL {
namespace Surface_mesh_flows {

/// Unit vertex normals, the area-weighted mean of the incident face normals:
///   n_i = normalize(sum_{f ni i} (x_b - x_a) x (x_c - x_a)), outward for counter-clockwise faces.
/// A vertex whose weighted sum vanishes gets the zero vector. Cost O(P + F).
inline Vertex_matrix vertex_normals(const Vertex_matrix& V, const Face_matrix& F) {
  Vertex_matrix N = Vertex_matrix::Zero(V.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::RowVector3d p = V.row(F(f, 0));
    const Eigen::RowVector3d n = (V.row(F(f, 1)) - p).cross(V.row(F(f, 2)) - p);
    for (int c = 0; c < 3; ++c) N.row(F(f, c)) += n;
  }
  for (Eigen::Index i = 0; i < N.rows(); ++i) {
    const double len = N.row(i).norm();
    if (len > 0) N.row(i) /= len;
  }
  return N;
}

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
