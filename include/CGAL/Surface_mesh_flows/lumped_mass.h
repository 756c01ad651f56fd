// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_LUMPED_MASS_H
#define CGAL_SURFACE_MESH_FLOWS_LUMPED_MASS_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>
#include <CGAL/Surface_mesh_flows/internal/face_cotangents.h>

namespace CGAL {
namespace Surface_mesh_flows {

/// How the diagonal mass M_ii (the area of vertex i's dual cell) is computed.
enum class Mass_kind {
  barycentric,  ///< 1/3 of the incident triangle areas (default)
  mixed_voronoi ///< Voronoi area, with the mixed rule for obtuse triangles (Meyer et al. 2003)
};

/// The lumped mass M as a vector of its P diagonal entries; sum_i M_ii = surface area for both
/// kinds. Cost O(P + F).
inline Vector lumped_mass(const Vertex_matrix& V, const Face_matrix& F,
                          Mass_kind kind = Mass_kind::barycentric) {
  Vector M = Vector::Zero(V.rows());
  const Vector A2 = internal::double_face_areas(V, F);
  if (kind == Mass_kind::barycentric) {
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int c = 0; c < 3; ++c) M(F(f, c)) += A2(f) / 6.0;
    return M;
  }
  const Vertex_matrix C = internal::face_cotangents(V, F);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const double area = 0.5 * A2(f);
    int obtuse = -1;
    for (int c = 0; c < 3; ++c)
      if (C(f, c) < 0) obtuse = c;
    for (int c = 0; c < 3; ++c) {
      if (obtuse >= 0) {
        M(F(f, c)) += obtuse == c ? area / 2 : area / 4;
        continue;
      }
      // Voronoi part of corner c: (|e_c,c+1|^2 cot(c+2) + |e_c,c+2|^2 cot(c+1)) / 8
      const int a = (c + 1) % 3, b = (c + 2) % 3;
      const double la = (V.row(F(f, a)) - V.row(F(f, c))).squaredNorm();
      const double lb = (V.row(F(f, b)) - V.row(F(f, c))).squaredNorm();
      M(F(f, c)) += (la * C(f, b) + lb * C(f, a)) / 8.0;
    }
  }
  return M;
}

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
