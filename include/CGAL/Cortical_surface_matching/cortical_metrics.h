// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_CORTICAL_SURFACE_MATCHING_CORTICAL_METRICS_H
#define CGAL_CORTICAL_SURFACE_MATCHING_CORTICAL_METRICS_H

#include <CGAL/Cortical_surface_matching/internal/Located_mesh.h>
#include <CGAL/Surface_mesh_matching/internal/parallel_for.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace CGAL {
namespace Cortical_surface_matching {

/// Dice overlap of two labellings of the same vertices, per label and averaged.
struct Dice_scores {
  std::map<int, double> per_label;  ///< label -> 2 |A_l & B_l| / (|A_l| + |B_l|)
  double mean = 0;                  ///< unweighted mean over `per_label`
};

/// Dice of labellings `a` and `b` (one label per vertex each) for every label occurring in
/// either, except those in `ignored` (default {0}: "unknown", the medial wall of DK
/// parcellations). Vertex counts, not areas. Cost O(P log L).
inline Dice_scores dice_scores(const std::vector<int>& a, const std::vector<int>& b,
                               const std::set<int>& ignored = {0}) {
  if (a.size() != b.size())
    throw Surface_mesh_flows::Invalid_input("dice_scores: labellings of " + std::to_string(a.size()) + " and " +
                                            std::to_string(b.size()) + " vertices");
  std::map<int, std::array<std::size_t, 3>> counts;  // |A_l|, |B_l|, |A_l & B_l|
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!ignored.count(a[i])) ++counts[a[i]][0];
    if (!ignored.count(b[i])) ++counts[b[i]][1];
    if (a[i] == b[i] && !ignored.count(a[i])) ++counts[a[i]][2];
  }
  Dice_scores d;
  for (const auto& [label, c] : counts) d.per_label[label] = 2.0 * double(c[2]) / double(c[0] + c[1]);
  for (const auto& [label, v] : d.per_label) d.mean += v / double(d.per_label.size());
  return d;
}

/// The mean distance between two curves given as point sets (rows of `a` and `b`), symmetric:
/// (mean_i min_j |a_i - b_j| + mean_j min_i |a_i - b_j|) / 2 (the text's Table 4.1 reports the
/// mean distance between corresponding sulcal curves). All pairs: O(n m).
inline double mean_curve_distance(const Surface_mesh_flows::Vertex_matrix& a, const Surface_mesh_flows::Vertex_matrix& b) {
  if (a.rows() == 0 || b.rows() == 0) throw Surface_mesh_flows::Invalid_input("mean_curve_distance: an empty curve");
  Eigen::VectorXd to_b = Eigen::VectorXd::Constant(a.rows(), std::numeric_limits<double>::infinity());
  Eigen::VectorXd to_a = Eigen::VectorXd::Constant(b.rows(), std::numeric_limits<double>::infinity());
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < b.rows(); ++j) {
      const double d = (a.row(i) - b.row(j)).squaredNorm();
      to_b(i) = std::min(to_b(i), d);
      to_a(j) = std::min(to_a(j), d);
    }
  return (to_b.cwiseSqrt().mean() + to_a.cwiseSqrt().mean()) / 2;
}

/// Distances between two triangle surfaces sampled at their vertices.
struct Surface_distances {
  double mean_first_to_second = 0;   ///< mean over the first surface's vertices of the distance to the second surface
  double mean_second_to_first = 0;
  double mean = 0;                   ///< the average of the two
  double hausdorff = 0;              ///< the largest vertex-to-surface distance, both ways (a lower bound of the exact one)
};

/// Vertex-to-surface distances between (V1, F1) and (V2, F2), through AABB trees.
/// Cost O((P1 + P2) log) after two O(F log F) tree builds; the queries run in parallel with TBB.
inline Surface_distances surface_distances(const Surface_mesh_flows::Vertex_matrix& V1, const Surface_mesh_flows::Face_matrix& F1,
                                           const Surface_mesh_flows::Vertex_matrix& V2, const Surface_mesh_flows::Face_matrix& F2) {
  const internal::Located_mesh first(V1, F1, "surface_distances: the first surface");
  const internal::Located_mesh second(V2, F2, "surface_distances: the second surface");
  auto distances = [](const Surface_mesh_flows::Vertex_matrix& V, const internal::Located_mesh& to) {
    Eigen::VectorXd e(V.rows());
    Surface_mesh_matching::internal::parallel_for(std::size_t(V.rows()), [&](std::size_t i) {
      e(Eigen::Index(i)) = to.distance(V.row(Eigen::Index(i)));
    });
    return e;
  };
  const Eigen::VectorXd to_second = distances(V1, second), to_first = distances(V2, first);
  Surface_distances d;
  d.mean_first_to_second = to_second.mean();
  d.mean_second_to_first = to_first.mean();
  d.hausdorff = std::max(to_second.maxCoeff(), to_first.maxCoeff());
  d.mean = (d.mean_first_to_second + d.mean_second_to_first) / 2;
  return d;
}

}  // namespace Cortical_surface_matching
}  // namespace CGAL

#endif
