// SPDX-License-Identifier: LGPL-3.0-or-later
// Refuses positions that create self-intersections the mesh did not have at the start.
#ifndef CGAL_SURFACE_MESH_FLOWS_INTERNAL_SELF_INTERSECTION_GUARD_H
#define CGAL_SURFACE_MESH_FLOWS_INTERNAL_SELF_INTERSECTION_GUARD_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <iterator>
#include <set>
#include <utility>
#include <vector>

namespace CGAL {
namespace Surface_mesh_flows {
namespace internal {

/// Uses Polygon_mesh_processing's exact-predicate self-intersection test (AABB boxes plus exact
/// triangle-triangle predicates): O(F log F) per check. Face pairs that already intersect at
/// construction are tolerated; any other pair makes a position set unacceptable.
class Self_intersection_guard {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
  using Face = Mesh::Face_index;

public:
  Self_intersection_guard(const Vertex_matrix& X, const Face_matrix& F) {
    std::vector<Mesh::Vertex_index> vs;
    for (Eigen::Index i = 0; i < X.rows(); ++i) vs.push_back(mesh_.add_vertex());
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      if (mesh_.add_face(vs[F(f, 0)], vs[F(f, 1)], vs[F(f, 2)]) == Mesh::null_face())
        throw Invalid_input("self-intersection guard: the faces do not form a manifold mesh");
    set_points(X);
    std::vector<std::pair<Face, Face>> pairs;
    Polygon_mesh_processing::self_intersections(mesh_, std::back_inserter(pairs));
    for (auto& p : pairs) initial_.insert(ordered(p));
  }

  /// Number of face pairs intersecting at construction.
  std::size_t initial_intersections() const { return initial_.size(); }

  /// True if the mesh with positions X has an intersecting face pair it did not have initially.
  bool creates_new_intersection(const Vertex_matrix& X) {
    set_points(X);
    if (initial_.empty()) return Polygon_mesh_processing::does_self_intersect(mesh_);
    std::vector<std::pair<Face, Face>> pairs;
    Polygon_mesh_processing::self_intersections(mesh_, std::back_inserter(pairs));
    return std::any_of(pairs.begin(), pairs.end(),
                       [&](const auto& p) { return initial_.count(ordered(p)) == 0; });
  }

private:
  static std::pair<Face, Face> ordered(const std::pair<Face, Face>& p) {
    return p.first < p.second ? p : std::make_pair(p.second, p.first);
  }
  void set_points(const Vertex_matrix& X) {
    for (auto v : mesh_.vertices())
      mesh_.point(v) = Kernel::Point_3(X(v.idx(), 0), X(v.idx(), 1), X(v.idx(), 2));
  }

  Mesh mesh_;
  std::set<std::pair<Face, Face>> initial_;
};

}  // namespace internal
}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
