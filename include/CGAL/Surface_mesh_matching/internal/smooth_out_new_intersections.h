// SPDX-License-Identifier: LGPL-3.0-or-later
// Removes the self-intersections that refining a matched coarse level creates: the finer
// level's detail, carried over in local frames, can poke through a nearby part the coarse
// level kept apart. The vertices around each new pair are moved halfway to their neighbours'
// mean, x_i <- (x_i + mean_{j ~ i} x_j) / 2, round after round, until no pair is new.
#ifndef CGAL_SURFACE_MESH_MATCHING_INTERNAL_SMOOTH_OUT_NEW_INTERSECTIONS_H
#define CGAL_SURFACE_MESH_MATCHING_INTERNAL_SMOOTH_OUT_NEW_INTERSECTIONS_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>
#include <CGAL/Surface_mesh_flows/internal/Self_intersection_guard.h>

#include <vector>

namespace CGAL {
namespace Surface_mesh_matching {
namespace internal {

/// Smooths X around its intersecting face pairs that (X, F) did not have at `tolerated_at`,
/// over the pairs' vertices and the rings around them (two, one more every 8 rounds a pair
/// persists), for at most `rounds` rounds. Returns the number of new pairs left.
inline std::size_t smooth_out_new_intersections(Surface_mesh_flows::Vertex_matrix& X,
                                                const Surface_mesh_flows::Face_matrix& F,
                                                const Surface_mesh_flows::Vertex_matrix& tolerated_at,
                                                int rounds = 80) {
  using Guard = Surface_mesh_flows::internal::Self_intersection_guard;
  Guard guard(tolerated_at, F);  // one guard for all rounds: its candidates outlast the small moves
  auto created_pairs = [&] {
    guard.creates_new_intersection(X);
    return guard.new_pairs();
  };
  std::vector<Guard::Face_pair> created = created_pairs();
  if (created.empty()) return 0;
  std::vector<std::vector<int>> neighbours(static_cast<std::size_t>(X.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      neighbours[std::size_t(F(f, k))].push_back(F(f, (k + 1) % 3));
      neighbours[std::size_t(F(f, (k + 1) % 3))].push_back(F(f, k));
    }
  for (int round = 0; round < rounds && !created.empty(); ++round) {
    std::vector<char> region(static_cast<std::size_t>(X.rows()), 0);
    for (const Guard::Face_pair& p : created)
      for (int f : {p.first, p.second})
        for (int k = 0; k < 3; ++k) region[std::size_t(F(f, k))] = 1;
    for (int ring = 0; ring < 2 + round / 8; ++ring) {
      std::vector<char> grown = region;
      for (std::size_t i = 0; i < region.size(); ++i)
        if (region[i])
          for (int j : neighbours[i]) grown[std::size_t(j)] = 1;
      region.swap(grown);
    }
    const Surface_mesh_flows::Vertex_matrix before = X;
    for (std::size_t i = 0; i < region.size(); ++i) {
      if (!region[i] || neighbours[i].empty()) continue;
      Eigen::RowVector3d mean = Eigen::RowVector3d::Zero();
      for (int j : neighbours[i]) mean += before.row(j);
      X.row(Eigen::Index(i)) = 0.5 * (before.row(Eigen::Index(i)) + mean / double(neighbours[i].size()));
    }
    created = created_pairs();
  }
  return created.size();
}

}  // namespace internal
}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
