// SPDX-License-Identifier: LGPL-3.0-or-later
// The single source of cotangent weights in the package.
#ifndef CGAL_SURFACE_MESH_FLOWS_INTERNAL_FACE_COTANGENTS_H
#define CGAL_SURFACE_MESH_FLOWS_INTERNAL_FACE_COTANGENTS_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>

namespace CGAL {
namespace Surface_mesh_flows {
namespace internal {

/// C(f, c) = cot of the angle of face f at its corner c = (e1 . e2) / |e1 x e2|, e1, e2 the
/// edges leaving that corner. Faces must have non-zero area (checked at extraction).
inline Vertex_matrix face_cotangents(const Vertex_matrix& V, const Face_matrix& F) {
  Vertex_matrix C(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const Eigen::RowVector3d p = V.row(F(f, c));
      const Eigen::RowVector3d e1 = V.row(F(f, (c + 1) % 3)) - p;
      const Eigen::RowVector3d e2 = V.row(F(f, (c + 2) % 3)) - p;
      C(f, c) = e1.dot(e2) / e1.cross(e2).norm();
    }
  return C;
}

/// Twice the area of each face.
inline Vector double_face_areas(const Vertex_matrix& V, const Face_matrix& F) {
  Vector A(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::RowVector3d p = V.row(F(f, 0));
    A(f) = (V.row(F(f, 1)) - p).cross(V.row(F(f, 2)) - p).norm();
  }
  return A;
}

}  // namespace internal
}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
