// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_ANGLE_DEFECT_H
#define CGAL_SURFACE_MESH_FLOWS_ANGLE_DEFECT_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>

#include <cmath>
#include <vector>

namespace CGAL {
namespace Surface_mesh_flows {

/// The integrated discrete Gaussian curvature (angle defect) per vertex:
///   Theta_i = 2 pi - sum of the corner angles at i   (interior vertex)
///   Theta_i = pi   - sum of the corner angles at i   (boundary vertex, geodesic curvature)
/// so that sum_i Theta_i = 2 pi chi (Gauss-Bonnet) on any mesh. `is_boundary` flags the
/// boundary vertices. The pointwise curvature is Theta_i / M_ii. Cost O(P + F).
inline Vector angle_defect(const Vertex_matrix& V, const Face_matrix& F,
                           const std::vector<bool>& is_boundary) {
  Vector theta(V.rows());
  for (Eigen::Index i = 0; i < V.rows(); ++i) theta(i) = is_boundary[i] ? M_PI : 2 * M_PI;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const Eigen::RowVector3d p = V.row(F(f, c));
      const Eigen::RowVector3d e1 = V.row(F(f, (c + 1) % 3)) - p;
      const Eigen::RowVector3d e2 = V.row(F(f, (c + 2) % 3)) - p;
      theta(F(f, c)) -= std::atan2(e1.cross(e2).norm(), e1.dot(e2));
    }
  return theta;
}

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
