// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_MATCHING_FIT_PART_MOTIONS_H
#define CGAL_SURFACE_MESH_MATCHING_FIT_PART_MOTIONS_H

#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>
#include <CGAL/Surface_mesh_flows/Flow_types.h>
#include <CGAL/Surface_mesh_flows/Part_segmentation.h>
#include <CGAL/Surface_mesh_flows/internal/Rigid_fit.h>

#include <string>
#include <vector>

namespace CGAL {
namespace Surface_mesh_matching {

/// The articulated pose nearest a noisy correspondence: each part k of `parts` gets the
/// mass-weighted rigid motion T_k (Kabsch) of its vertices at `rest` onto their `images`, and
/// every vertex the blend of its parts' motions by the part weights phi_k of `parts`:
///   x_i = sum_k phi_k(i) T_k(x_i^rest)
/// A spectral start's images scatter by the target's sampling and more; flowing a template
/// onto them under a prior with a non-rigid part copies that scatter into the template, which
/// the distance flow cannot undo along the surface. The fitted pose keeps only what the parts'
/// rigid motions explain. O(P K) with K parts (the weights are sparse).
/// \throws Surface_mesh_flows::Invalid_input for an image count other than the vertex count.
inline Surface_mesh_flows::Vertex_matrix fit_part_motions(const Surface_mesh_flows::Discrete_geometry& rest,
                                                          const Surface_mesh_flows::Part_segmentation& parts,
                                                          const Surface_mesh_flows::Vertex_matrix& images) {
  namespace SMF = Surface_mesh_flows;
  const Eigen::Index P = rest.number_of_vertices();
  if (images.rows() != P || parts.number_of_vertices() != P)
    throw SMF::Invalid_input("fit_part_motions: " + std::to_string(images.rows()) + " images and " +
                             std::to_string(parts.number_of_vertices()) + " part labels for " +
                             std::to_string(P) + " vertices");
  std::vector<SMF::internal::Rigid_fit> motions;
  for (int k = 0; k < parts.number_of_parts(); ++k) {
    SMF::Vector w = SMF::Vector::Zero(P);  // the part's own vertices
    for (Eigen::Index i = 0; i < P; ++i)
      if (parts.part_of_vertex()[std::size_t(i)] == k) w(i) = rest.mass()(i);
    motions.emplace_back(rest.positions(), images, w);
  }
  SMF::Vertex_matrix fitted = SMF::Vertex_matrix::Zero(P, 3);
  const SMF::Sparse_matrix& phi = parts.weights();
  for (int k = 0; k < phi.outerSize(); ++k)
    for (SMF::Sparse_matrix::InnerIterator it(phi, k); it; ++it)
      fitted.row(it.row()) += it.value() * motions[std::size_t(it.col())].point(rest.positions().row(it.row()));
  return fitted;
}

}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
