// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_SDF_PART_LABELS_H
#define CGAL_SURFACE_MESH_FLOWS_SDF_PART_LABELS_H

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>
#include <CGAL/Surface_mesh_flows/Part_segmentation.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/mesh_segmentation.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace CGAL {
namespace Surface_mesh_flows {

/// Settings of `sdf_part_labels()`.
struct Sdf_part_labels_options {
  int clusters = 5;                 ///< k of CGAL's soft clustering of the SDF values
  double smoothing_lambda = 0.26;   ///< CGAL's graph-cut smoothness (its default), in [0, 1]
  double minimum_part_area = 0.02;  ///< parts of less area (a fraction of the total) are merged
};

/// Part labels of a template from its shape alone: CGAL's shape diameter function and its
/// graph-cut segmentation (`sdf_values()`, `segmentation_from_sdf_values()`: the mesh's local
/// thickness, clustered into `clusters` levels, cut along concave creases), for the
/// quasi-articulated prior when neither labels nor a correspondence are at hand. Each vertex
/// takes the segment most of its faces' area lies in; each connected piece becomes a part
/// (`split_disconnected_parts()`); a part under `minimum_part_area` joins the neighbour it
/// shares the most edges with, smallest first. Labels 0..K-1, largest part first.
/// The parts follow thickness: a limb against a torso, not the elbow in the middle of an arm.
/// Cost: that of CGAL's SDF (a ray cast per face through an AABB tree) and graph cut.
/// \throws Invalid_input for settings out of range.
inline std::vector<int> sdf_part_labels(const Discrete_geometry& g, const Sdf_part_labels_options& options = {}) {
  if (options.clusters < 1 || !(options.smoothing_lambda >= 0 && options.smoothing_lambda <= 1) ||
      !(options.minimum_part_area >= 0 && options.minimum_part_area < 1))
    throw Invalid_input("sdf_part_labels: clusters must be at least 1, the smoothing in [0, 1] and the "
                        "minimum part area in [0, 1)");
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
  Mesh mesh;
  const Vertex_matrix& X = g.positions();
  for (Eigen::Index i = 0; i < X.rows(); ++i) mesh.add_vertex(Kernel::Point_3(X(i, 0), X(i, 1), X(i, 2)));
  for (Eigen::Index f = 0; f < g.faces().rows(); ++f)
    mesh.add_face(Mesh::Vertex_index(std::uint32_t(g.faces()(f, 0))), Mesh::Vertex_index(std::uint32_t(g.faces()(f, 1))),
                  Mesh::Vertex_index(std::uint32_t(g.faces()(f, 2))));
  auto sdf = mesh.add_property_map<Mesh::Face_index, double>("f:sdf").first;
  auto segment = mesh.add_property_map<Mesh::Face_index, std::size_t>("f:segment").first;
  CGAL::sdf_values(mesh, sdf);
  CGAL::segmentation_from_sdf_values(mesh, sdf, segment, std::size_t(options.clusters), options.smoothing_lambda);

  // Vertex labels: the segment of most incident face area.
  const auto P = std::size_t(X.rows());
  std::vector<std::map<std::size_t, double>> area_by_segment(P);
  for (Mesh::Face_index f : faces(mesh)) {
    const double area = CGAL::Polygon_mesh_processing::face_area(f, mesh);
    for (Mesh::Vertex_index v : vertices_around_face(mesh.halfedge(f), mesh)) area_by_segment[v.idx()][segment[f]] += area;
  }
  std::vector<int> labels(P, 0);
  for (std::size_t i = 0; i < P; ++i)
    if (!area_by_segment[i].empty())
      labels[i] = int(std::max_element(area_by_segment[i].begin(), area_by_segment[i].end(),
                                       [](const auto& a, const auto& b) { return a.second < b.second; })->first);
  labels = split_disconnected_parts(g, labels);

  // Small parts into the neighbour sharing the most edges, smallest first.
  const double minimum_area = options.minimum_part_area * g.area();
  std::set<int> isolated;  // components of their own stay parts
  while (true) {
    std::map<int, double> area;
    for (std::size_t i = 0; i < P; ++i) area[labels[i]] += g.mass()(Eigen::Index(i));
    int smallest = -1;
    for (const auto& [label, a] : area)
      if (a < minimum_area && !isolated.count(label) && (smallest < 0 || a < area[smallest])) smallest = label;
    if (smallest < 0) break;
    std::map<int, int> shared;
    for (const auto& [i, j] : g.edges())
      if ((labels[std::size_t(i)] == smallest) != (labels[std::size_t(j)] == smallest))
        ++shared[labels[std::size_t(labels[std::size_t(i)] == smallest ? j : i)]];
    if (shared.empty()) {
      isolated.insert(smallest);
      continue;
    }
    const int into = std::max_element(shared.begin(), shared.end(),
                                      [](const auto& a, const auto& b) { return a.second < b.second; })->first;
    std::replace(labels.begin(), labels.end(), smallest, into);
  }

  // 0..K-1, largest first.
  std::map<int, int> size;
  for (int l : labels) ++size[l];
  std::vector<int> order;
  for (const auto& [l, n] : size) order.push_back(l);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return size[a] > size[b]; });
  std::map<int, int> renumbered;
  for (std::size_t k = 0; k < order.size(); ++k) renumbered[order[k]] = int(k);
  for (int& l : labels) l = renumbered[l];
  return labels;
}

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
