// SPDX-License-Identifier: LGPL-3.0-or-later
// Reproducible noise for demos and benchmarks: each vertex moved along its normal.
#ifndef DEFORMABLE_SHAPES_MESH_NOISE_H
#define DEFORMABLE_SHAPES_MESH_NOISE_H

#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>

#include <cmath>
#include <random>

namespace command_line {

/// Moves every vertex along its unit normal by N(0, sigma^2), sigma = `relative_sigma` times the
/// bounding-box diagonal; the same seed gives the same mesh.
template <class Mesh>
void add_normal_noise(Mesh& mesh, double relative_sigma, unsigned seed) {
  const CGAL::Bbox_3 b = CGAL::Polygon_mesh_processing::bbox(mesh);
  const double diagonal = std::sqrt(std::pow(b.xmax() - b.xmin(), 2) + std::pow(b.ymax() - b.ymin(), 2) +
                                    std::pow(b.zmax() - b.zmin(), 2));
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0, relative_sigma * diagonal);
  using Vector = typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel::Vector_3;
  auto normals = mesh.template add_property_map<typename Mesh::Vertex_index, Vector>("v:noise_normal").first;
  CGAL::Polygon_mesh_processing::compute_vertex_normals(mesh, normals);
  for (auto v : mesh.vertices()) mesh.point(v) = mesh.point(v) + normal(rng) * normals[v];
  mesh.remove_property_map(normals);
}

}  // namespace command_line

#endif
