// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_CORTICAL_SURFACE_MATCHING_TRANSFER_FIELDS_H
#define CGAL_CORTICAL_SURFACE_MATCHING_TRANSFER_FIELDS_H

#include <CGAL/Cortical_surface_matching/Surface_map.h>

#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/property_map.h>

#include <string>
#include <vector>

namespace CGAL {
namespace Cortical_surface_matching {

/// How a label is read at a surface point.
enum class Label_rule {
  /// the label with the largest total barycentric weight among the face's corners, ties to the
  /// nearest corner: two corners of one label win near the face's middle, a point at a corner
  /// takes that corner's label (so the transfer between identical surfaces is the identity)
  majority,
  nearest_corner   ///< the label of the corner with the largest barycentric weight
};

namespace internal {
inline void check_field_size(std::size_t field, const std::vector<Surface_point>& located, const char* what) {
  for (const Surface_point& s : located)
    for (int v : s.corners)
      if (v < 0 || std::size_t(v) >= field)
        throw Surface_mesh_flows::Invalid_input(std::string(what) + ": the field has " + std::to_string(field) +
                                                " values but a surface point refers to vertex " + std::to_string(v));
}
}  // namespace internal

/// Labels of a surface carried to points located on it (field transfer T -> S: `located` are
/// the template vertices' points on the subject, `labels` one per subject vertex). Returns one
/// label per located point. Cost O(n).
inline std::vector<int> transfer_labels(const std::vector<Surface_point>& located, const std::vector<int>& labels,
                                        Label_rule rule = Label_rule::majority) {
  internal::check_field_size(labels.size(), located, "transfer_labels");
  std::vector<int> out(located.size());
  for (std::size_t i = 0; i < located.size(); ++i) {
    const Surface_point& s = located[i];
    std::size_t nearest = 0;
    for (std::size_t c = 1; c < 3; ++c)
      if (s.weights[c] > s.weights[nearest]) nearest = c;
    const int l0 = labels[std::size_t(s.corners[0])], l1 = labels[std::size_t(s.corners[1])],
              l2 = labels[std::size_t(s.corners[2])];
    int label = labels[std::size_t(s.corners[nearest])];
    if (rule == Label_rule::majority) {
      const std::array<int, 3> l{l0, l1, l2};
      double best = 0;
      for (std::size_t c = 0; c < 3; ++c) {
        double total = 0;
        for (std::size_t e = 0; e < 3; ++e)
          if (l[e] == l[c]) total += s.weights[e];
        if (total > best + 1e-12) {  // equal totals keep the nearest corner's label
          best = total;
          label = l[c];
        }
      }
      double nearest_total = 0;
      for (std::size_t e = 0; e < 3; ++e)
        if (l[e] == l[nearest]) nearest_total += s.weights[e];
      if (nearest_total >= best - 1e-12) label = l[nearest];
    }
    out[i] = label;
  }
  return out;
}

/// A scalar field (curvature, thickness, sulcal depth; one value per surface vertex) carried to
/// located points by barycentric interpolation: out_i = sum_c w_c field(corner_c). Cost O(n).
inline Surface_mesh_flows::Vector transfer_scalars(const std::vector<Surface_point>& located,
                                                   const Surface_mesh_flows::Vector& field) {
  internal::check_field_size(std::size_t(field.size()), located, "transfer_scalars");
  Surface_mesh_flows::Vector out(Eigen::Index(located.size()));
  for (std::size_t i = 0; i < located.size(); ++i) {
    double v = 0;
    for (std::size_t c = 0; c < 3; ++c) v += located[i].weights[c] * field(located[i].corners[c]);
    out(Eigen::Index(i)) = v;
  }
  return out;
}

/// The inverse direction through the map (template labels S -> subject T): each subject vertex
/// is located on the template mapped onto T (S's faces at the `mapped` positions, closest point,
/// `locate_points()`) and reads `template_labels` there with `rule`, as `transfer_labels()` reads
/// T's labels at the template's points. A subject vertex that no mapped triangle covers (the map
/// need not be onto) takes the closest mapped triangle's label. Cost O((F + q) log F).
/// \throws Surface_mesh_flows::Invalid_input if the label count is not the template's vertex count
inline std::vector<int> transfer_labels_to_subject(const Surface_mesh_flows::Vertex_matrix& mapped,
                                                   const Surface_mesh_flows::Face_matrix& template_faces,
                                                   const std::vector<int>& template_labels,
                                                   const Surface_mesh_flows::Vertex_matrix& subject_vertices,
                                                   Label_rule rule = Label_rule::majority) {
  if (template_labels.size() != std::size_t(mapped.rows()))
    throw Surface_mesh_flows::Invalid_input("transfer_labels_to_subject: " + std::to_string(template_labels.size()) +
                                            " labels for " + std::to_string(mapped.rows()) + " template vertices");
  return transfer_labels(locate_points(subject_vertices, mapped, template_faces), template_labels, rule);
}

/// The inverse direction by nearest point (template labels S -> subject T): each query point (a subject vertex)
/// takes the label of the nearest of the `mapped` points (the template vertices mapped onto the
/// subject), found with a kd-tree (CGAL Spatial_searching). `labels` has one label per mapped
/// point. Cost O((n + q) log n).
inline std::vector<int> transfer_labels_by_nearest_point(const Surface_mesh_flows::Vertex_matrix& mapped,
                                                         const std::vector<int>& labels,
                                                         const Surface_mesh_flows::Vertex_matrix& queries) {
  if (labels.size() != std::size_t(mapped.rows()))
    throw Surface_mesh_flows::Invalid_input("transfer_labels_by_nearest_point: " + std::to_string(labels.size()) +
                                            " labels for " + std::to_string(mapped.rows()) + " points");
  if (mapped.rows() == 0) throw Surface_mesh_flows::Invalid_input("transfer_labels_by_nearest_point: no points");
  using Point = internal::Kernel::Point_3;
  using Map = Pointer_property_map<Point>::type;
  using Traits = Search_traits_adapter<std::size_t, Map, Search_traits_3<internal::Kernel>>;
  using Search = Orthogonal_k_neighbor_search<Traits>;
  std::vector<Point> points;
  points.reserve(std::size_t(mapped.rows()));
  for (Eigen::Index i = 0; i < mapped.rows(); ++i) points.emplace_back(mapped(i, 0), mapped(i, 1), mapped(i, 2));
  const Map map = make_property_map(points);
  std::vector<std::size_t> ids(points.size());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = i;
  typename Search::Tree tree(ids.begin(), ids.end(), typename Search::Splitter(), Traits(map));
  std::vector<int> out(std::size_t(queries.rows()));
  for (Eigen::Index q = 0; q < queries.rows(); ++q) {
    Search search(tree, Point(queries(q, 0), queries(q, 1), queries(q, 2)), 1, 0, true,
                  typename Search::Distance(map));
    out[std::size_t(q)] = labels[search.begin()->first];
  }
  return out;
}

}  // namespace Cortical_surface_matching
}  // namespace CGAL

#endif
