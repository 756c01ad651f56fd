// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_MATCHING_MOTION_SEGMENTATION_H
#define CGAL_SURFACE_MESH_MATCHING_MOTION_SEGMENTATION_H

#include <CGAL/boost/graph/alpha_expansion_graphcut.h>
#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>
#include <CGAL/Surface_mesh_flows/Flow_types.h>
#include <CGAL/Surface_mesh_flows/internal/Rigid_fit.h>
#include <CGAL/Surface_mesh_matching/internal/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

namespace CGAL {
namespace Surface_mesh_matching {

/// Settings of `motion_segmentation()`; lengths are fractions of the rest shape's bounding-box
/// diagonal s, areas of its total area.
struct Motion_segmentation_options {
  /// r: each proposed motion is the rigid fit of the vertices within this graph distance of a
  /// seed (a ball that spans a limb's cross-section, so that the fit sees its rotation); seeds
  /// are 2r apart.
  double neighbourhood_radius = 0.05;
  /// tau: the scale of a vertex's misfit under a part's motion; a misfit beyond 2 tau counts as
  /// 2 tau (an outlier of the images). About the scatter of a spectral start's images (1-2% RMS):
  /// on the armadillo, man and camel pose pairs 0.02 found the bent limbs (fitted pose 0.51-0.63%
  /// RMS, against 0.34-0.51% with the bends' own parts); 0.03 let the torso take in a limb
  /// (1.1-1.3%), 0.015 split one (man: 0.98%).
  double tolerance = 0.02;
  /// Parts of less area are merged into the neighbouring part whose motion fits them best.
  double minimum_part_area = 0.02;
  /// Rounds of labelling (graph cut) and refitting of the parts' motions.
  int rounds = 4;
  /// beta: the cost of a part boundary per unit of length, in units of tau.
  double boundary_weight = 1;
};

/// Part labels of the near-rigid pieces of a deformation: `rest` (X, P vertices) moved to
/// `images` (Y, one row per vertex; e.g. `spectral_start_positions()`), with no labels given.
/// The labels feed `Part_segmentation` and the quasi-articulated prior. A labelling by rigid
/// motions that minimizes (propose, expand, refit: multi-model fitting by graph cut)
///   E(k, T) = sum_i m_i min(|T_k(i) x_i - y_i|^2, 4 tau^2) / tau^2 + beta tau sum_{cut edges} |e|
/// (area against boundary length times tau: independent of the sampling).
/// 1. Proposals: seeds in increasing residual of their own fit, 2r apart; each proposes the
///    mass-weighted rigid motion (Kabsch) of its graph ball of radius r onto the images.
/// 2. Rounds: the labels minimizing E for the current motions (CGAL's alpha expansion); each
///    connected piece of a label becomes a part; parts under `minimum_part_area` join the
///    neighbour whose motion fits them best; two neighbouring parts merge while one motion fitted
///    to both lowers E; every part's motion is refitted to its vertices.
/// Returns labels 0..K-1, largest part first; every part is connected. Near-rigid limbs give one
/// part each; a smoothly bending region gives a chain of parts whose motions differ by about tau.
/// Cost: O(P n_r log n_r) for the local fits (n_r vertices per ball, in parallel with TBB), then
/// per round K max-flows over the mesh graph (K motions) and O(K E) for the merging.
/// \throws Surface_mesh_flows::Invalid_input for a wrong image count, non-finite images, or
///         settings out of range.
inline std::vector<int> motion_segmentation(const Surface_mesh_flows::Discrete_geometry& rest,
                                            const Surface_mesh_flows::Vertex_matrix& images,
                                            const Motion_segmentation_options& options = {}) {
  namespace SMF = Surface_mesh_flows;
  using Motion = SMF::internal::Rigid_fit;
  const Eigen::Index P = rest.number_of_vertices();
  if (images.rows() != P)
    throw SMF::Invalid_input("motion_segmentation: " + std::to_string(images.rows()) + " images for " +
                             std::to_string(P) + " vertices");
  if (!images.allFinite()) throw SMF::Invalid_input("motion_segmentation: the images are not all finite");
  if (!(options.neighbourhood_radius > 0) || !(options.tolerance > 0) || !(options.minimum_part_area >= 0) ||
      !(options.minimum_part_area < 1) || options.rounds < 1 || !(options.boundary_weight >= 0))
    throw SMF::Invalid_input("motion_segmentation: the radius and tolerance must be positive, the minimum "
                             "part area in [0, 1), the rounds at least 1 and the boundary weight non-negative");
  const SMF::Vertex_matrix& X = rest.positions();
  const SMF::Vector& mass = rest.mass();
  const auto& rings = rest.one_rings();
  const double diagonal = rest.bounding_box_diagonal();
  const double radius = options.neighbourhood_radius * diagonal;
  const double tau2 = std::pow(options.tolerance * diagonal, 2);

  auto fit_on = [&](const std::vector<int>& vertices) {
    SMF::Vertex_matrix from(Eigen::Index(vertices.size()), 3), to(Eigen::Index(vertices.size()), 3);
    SMF::Vector w(Eigen::Index(vertices.size()));
    for (std::size_t k = 0; k < vertices.size(); ++k) {
      from.row(Eigen::Index(k)) = X.row(vertices[k]);
      to.row(Eigen::Index(k)) = images.row(vertices[k]);
      w(Eigen::Index(k)) = mass(vertices[k]);
    }
    return Motion(from, to, w);
  };
  auto misfit = [&](const Motion& T, int v) {  // the data term of E at vertex v
    return mass(v) * std::min((T.point(X.row(v)) - images.row(v)).squaredNorm(), 4 * tau2) / tau2;
  };
  auto misfit_on = [&](const Motion& T, const std::vector<int>& vertices) {
    double sum = 0;
    for (int v : vertices) sum += misfit(T, v);
    return sum;
  };
  auto edge_cost = [&](int i, int j) {
    return options.boundary_weight * std::sqrt(tau2) * (X.row(i) - X.row(j)).norm();
  };

  // 1. Proposals from the local fits on graph balls (bounded Dijkstra; edge lengths at rest).
  std::vector<Motion> local(static_cast<std::size_t>(P));
  std::vector<double> residual(static_cast<std::size_t>(P));
  internal::parallel_for(std::size_t(P), [&](std::size_t seed) {
    std::vector<int> ball;
    std::unordered_set<int> settled;
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    queue.push({0.0, int(seed)});
    while (!queue.empty()) {
      const auto [d, v] = queue.top();
      queue.pop();
      if (!settled.insert(v).second) continue;
      ball.push_back(v);
      for (int u : rings[std::size_t(v)]) {
        const double du = d + (X.row(u) - X.row(v)).norm();
        if (du <= radius) queue.push({du, u});
      }
    }
    local[seed] = fit_on(ball);
    residual[seed] = misfit_on(local[seed], ball);
  });
  std::vector<int> order(static_cast<std::size_t>(P));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return residual[std::size_t(a)] < residual[std::size_t(b)]; });
  std::vector<Motion> motions;
  std::vector<int> seeds;
  for (int v : order)
    if (std::none_of(seeds.begin(), seeds.end(), [&](int s) { return (X.row(s) - X.row(v)).norm() < 2 * radius; })) {
      seeds.push_back(v);
      motions.push_back(local[std::size_t(v)]);
    }

  std::vector<std::pair<std::size_t, std::size_t>> edges;
  std::vector<double> edge_costs;
  for (const auto& [i, j] : rest.edges()) {
    edges.emplace_back(std::size_t(i), std::size_t(j));
    edge_costs.push_back(edge_cost(i, j));
  }
  std::vector<int> label(static_cast<std::size_t>(P), 0);
  std::vector<std::vector<int>> parts;
  // One part per connected component of each label, numbered from 0.
  auto split_components = [&] {
    std::vector<int> component(static_cast<std::size_t>(P), -1);
    parts.clear();
    for (int seed = 0; seed < int(P); ++seed) {
      if (component[std::size_t(seed)] >= 0) continue;
      std::vector<int> members{seed};
      component[std::size_t(seed)] = int(parts.size());
      for (std::size_t k = 0; k < members.size(); ++k)
        for (int u : rings[std::size_t(members[k])])
          if (component[std::size_t(u)] < 0 && label[std::size_t(u)] == label[std::size_t(seed)]) {
            component[std::size_t(u)] = int(parts.size());
            members.push_back(u);
          }
      parts.push_back(std::move(members));
    }
    label = std::move(component);
  };
  auto join = [&](int from, int into) {
    for (int v : parts[std::size_t(from)]) label[std::size_t(v)] = into;
    parts[std::size_t(into)].insert(parts[std::size_t(into)].end(), parts[std::size_t(from)].begin(),
                                    parts[std::size_t(from)].end());
    parts[std::size_t(from)].clear();
  };
  auto neighbours_of = [&](int k) {
    std::vector<int> neighbours;
    for (int v : parts[std::size_t(k)])
      for (int u : rings[std::size_t(v)])
        if (label[std::size_t(u)] != k) neighbours.push_back(label[std::size_t(u)]);
    std::sort(neighbours.begin(), neighbours.end());
    neighbours.erase(std::unique(neighbours.begin(), neighbours.end()), neighbours.end());
    return neighbours;
  };
  auto area_of = [&](int k) {
    double a = 0;
    for (int v : parts[std::size_t(k)]) a += mass(v);
    return a;
  };
  // Small parts, smallest first, into the neighbour whose motion fits them best.
  auto merge_small_parts = [&] {
    const double minimum_area = options.minimum_part_area * rest.area();
    std::vector<bool> isolated(parts.size(), false);  // a component of its own stays a part
    while (true) {
      int smallest = -1;
      double smallest_area = minimum_area;
      for (int k = 0; k < int(parts.size()); ++k)
        if (!parts[std::size_t(k)].empty() && !isolated[std::size_t(k)])
          if (const double a = area_of(k); a < smallest_area) {
            smallest = k;
            smallest_area = a;
          }
      if (smallest < 0) return;
      int best = -1;
      double best_cost = std::numeric_limits<double>::infinity();
      for (int k : neighbours_of(smallest))
        if (const double c = misfit_on(fit_on(parts[std::size_t(k)]), parts[std::size_t(smallest)]); c < best_cost) {
          best_cost = c;
          best = k;
        }
      if (best < 0) isolated[std::size_t(smallest)] = true;
      else join(smallest, best);
    }
  };
  // Neighbouring parts whose joint motion lowers E, the largest decrease first.
  auto merge_alike_parts = [&] {
    while (true) {
      std::vector<double> own(parts.size(), 0);
      for (int k = 0; k < int(parts.size()); ++k)
        if (!parts[std::size_t(k)].empty()) own[std::size_t(k)] = misfit_on(fit_on(parts[std::size_t(k)]), parts[std::size_t(k)]);
      std::map<std::pair<int, int>, double> boundary;  // cut cost between neighbouring parts
      for (const auto& [i, j] : rest.edges())
        if (label[std::size_t(i)] != label[std::size_t(j)])
          boundary[std::minmax(label[std::size_t(i)], label[std::size_t(j)])] += edge_cost(i, j);
      double best_gain = 0;
      std::pair<int, int> best{-1, -1};
      for (const auto& [pair, cut] : boundary) {
        std::vector<int> both = parts[std::size_t(pair.first)];
        both.insert(both.end(), parts[std::size_t(pair.second)].begin(), parts[std::size_t(pair.second)].end());
        const double gain = own[std::size_t(pair.first)] + own[std::size_t(pair.second)] + cut - misfit_on(fit_on(both), both);
        if (gain > best_gain) {
          best_gain = gain;
          best = pair;
        }
      }
      if (best.first < 0) return;
      join(best.second, best.first);
    }
  };

  // 2. Rounds of labelling and refitting.
  for (int round = 0; round < options.rounds; ++round) {
    std::vector<std::vector<double>> cost(motions.size(), std::vector<double>(static_cast<std::size_t>(P)));
    internal::parallel_for(motions.size(), [&](std::size_t k) {
      for (int v = 0; v < int(P); ++v) cost[k][std::size_t(v)] = misfit(motions[k], v);
    });
    std::vector<std::size_t> cut(static_cast<std::size_t>(P));
    for (std::size_t v = 0; v < cut.size(); ++v) {  // the best motion of each vertex to begin with
      cut[v] = 0;
      for (std::size_t k = 1; k < motions.size(); ++k)
        if (cost[k][v] < cost[cut[v]][v]) cut[v] = k;
    }
    if (motions.size() > 1) CGAL::alpha_expansion_graphcut(edges, edge_costs, cost, cut);
    label.assign(cut.begin(), cut.end());
    split_components();
    merge_small_parts();
    merge_alike_parts();
    // Labels 0..K-1, largest first, and their motions refitted.
    std::vector<int> kept;
    for (int k = 0; k < int(parts.size()); ++k)
      if (!parts[std::size_t(k)].empty()) kept.push_back(k);
    std::stable_sort(kept.begin(), kept.end(),
                     [&](int a, int b) { return parts[std::size_t(a)].size() > parts[std::size_t(b)].size(); });
    std::vector<int> renumbered(parts.size(), -1);
    std::vector<std::vector<int>> sorted;
    motions.clear();
    for (std::size_t k = 0; k < kept.size(); ++k) {
      renumbered[std::size_t(kept[k])] = int(k);
      sorted.push_back(std::move(parts[std::size_t(kept[k])]));
      motions.push_back(fit_on(sorted.back()));
    }
    parts = std::move(sorted);
    for (int& l : label) l = renumbered[std::size_t(l)];
  }
  return label;
}

}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
