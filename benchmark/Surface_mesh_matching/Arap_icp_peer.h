// SPDX-License-Identifier: LGPL-3.0-or-later
// The matching benchmark's peer: non-rigid ICP with an as-rigid-as-possible term, the scheme of
// CGAL's proposed non-rigid registration (closest target points as correspondences, an ARAP
// deformation towards them, repeated). CGAL 5.5 ships no registration, so it is assembled here
// from CGAL's Surface_mesh_deformation and AABB tree.
#ifndef BENCHMARK_ARAP_ICP_PEER_H
#define BENCHMARK_ARAP_ICP_PEER_H

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Surface_mesh_deformation.h>

#include <chrono>
#include <utility>
#include <vector>

struct Arap_icp_options {
  int iterations = 40;            ///< correspondence updates at most
  double seconds = 30;            ///< or until this much time has passed
  double step = 0.5;              ///< each update moves the controls this far towards their closest points
  std::size_t controls = 1000;    ///< vertices whose closest points steer the deformation
  unsigned int arap_iterations = 5;
};

/// Deforms `mesh` towards `target`; `landmarks` are (template vertex, target point) pairs held
/// exactly. Returns the number of correspondence updates run.
template <class Mesh>
int arap_icp(Mesh& mesh, const Mesh& target,
             const std::vector<std::pair<typename Mesh::Vertex_index, typename Mesh::Point>>& landmarks,
             const Arap_icp_options& options = {}) {
  using Vertex = typename Mesh::Vertex_index;
  using Kernel = typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, CGAL::AABB_face_graph_triangle_primitive<Mesh>>>;
  const auto start = std::chrono::steady_clock::now();
  Tree tree(faces(target).first, faces(target).second, target);
  tree.accelerate_distance_queries();

  CGAL::Surface_mesh_deformation<Mesh, CGAL::Default, CGAL::Default, CGAL::SRE_ARAP> deformation(mesh);
  deformation.insert_roi_vertices(vertices(mesh).first, vertices(mesh).second);
  std::vector<Vertex> samples;
  const std::size_t stride = std::max<std::size_t>(1, num_vertices(mesh) / options.controls);
  std::size_t k = 0;
  for (Vertex v : vertices(mesh))
    if (k++ % stride == 0) samples.push_back(v);
  for (Vertex v : samples) deformation.insert_control_vertex(v);
  for (const auto& [v, p] : landmarks) deformation.insert_control_vertex(v);
  if (!deformation.preprocess()) return 0;

  int updates = 0;
  for (; updates < options.iterations; ++updates) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > options.seconds) break;
    for (Vertex v : samples) {
      const auto& x = mesh.point(v);
      deformation.set_target_position(v, x + options.step * (tree.closest_point(x) - x));
    }
    for (const auto& [v, p] : landmarks) deformation.set_target_position(v, p);
    deformation.deform(options.arap_iterations, 0);
  }
  return updates;
}

#endif
