// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_CORTICAL_SURFACE_MATCHING_LABEL_BOUNDARY_H
#define CGAL_CORTICAL_SURFACE_MATCHING_LABEL_BOUNDARY_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>

#include <algorithm>
#include <string>
#include <vector>

namespace CGAL {
namespace Cortical_surface_matching {

/// The boundary between two labels of a parcellation as a curve: the vertices with label `a`
/// that have an edge to a vertex with label `b`, in increasing index order (a point set; the
/// curve constraints and the curve distance do not need an order). This is how curves are
/// obtained on parcellated surfaces without traced sulci (e.g. the DK boundary between the
/// precentral and postcentral gyri follows the central sulcus).
/// \param F the faces (#F x 3)  \param labels one label per vertex (P)
/// \throws Surface_mesh_flows::Invalid_input if a label is absent or the two labels never touch
/// Cost O(F).
inline std::vector<int> label_boundary(const Surface_mesh_flows::Face_matrix& F, const std::vector<int>& labels,
                                       int a, int b) {
  if (a == b) throw Surface_mesh_flows::Invalid_input("label boundary " + std::to_string(a) + ":" + std::to_string(b) +
                                                      ": the two labels must differ");
  const bool has_a = std::find(labels.begin(), labels.end(), a) != labels.end();
  const bool has_b = std::find(labels.begin(), labels.end(), b) != labels.end();
  if (!has_a || !has_b)
    throw Surface_mesh_flows::Invalid_input("label boundary " + std::to_string(a) + ":" + std::to_string(b) +
                                            ": label " + std::to_string(has_a ? b : a) + " does not occur");
  std::vector<char> on(labels.size(), 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int u = F(f, c), v = F(f, (c + 1) % 3);
      if (u < 0 || v < 0 || std::size_t(u) >= labels.size() || std::size_t(v) >= labels.size())
        throw Surface_mesh_flows::Invalid_input("label boundary: " + std::to_string(labels.size()) +
                                                " labels, but a face refers to vertex " + std::to_string(std::max(u, v)));
      if (labels[std::size_t(u)] == a && labels[std::size_t(v)] == b) on[std::size_t(u)] = 1;
      if (labels[std::size_t(v)] == a && labels[std::size_t(u)] == b) on[std::size_t(v)] = 1;
    }
  std::vector<int> out;
  for (std::size_t i = 0; i < on.size(); ++i)
    if (on[i]) out.push_back(int(i));
  if (out.empty())
    throw Surface_mesh_flows::Invalid_input("label boundary " + std::to_string(a) + ":" + std::to_string(b) +
                                            ": the two labels are not adjacent");
  return out;
}

}  // namespace Cortical_surface_matching
}  // namespace CGAL

#endif
