// SPDX-License-Identifier: LGPL-3.0-or-later
// Refuses positions that create self-intersections the mesh did not have: exact predicates on
// the face pairs that can meet, a list kept while no vertex moves far.
#ifndef CGAL_SURFACE_MESH_FLOWS_INTERNAL_SELF_INTERSECTION_GUARD_H
#define CGAL_SURFACE_MESH_FLOWS_INTERNAL_SELF_INTERSECTION_GUARD_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>

#include <CGAL/Box_intersection_d/Box_with_info_d.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Surface_mesh_flows {
namespace internal {

/// The decision rules are Polygon_mesh_processing::self_intersections' (exact predicates):
/// faces sharing an edge intersect when they fold onto each other (coplanar, the opposite
/// vertices on one side of the edge), faces sharing a vertex when an opposite edge meets the
/// other triangle, other faces when the triangles meet. Written here rather than calling it
/// per trial step because its box search and neighbour classification are redone on every call:
/// the pairs sharing a vertex or an edge are fixed by the connectivity, and the other candidate
/// pairs (boxes padded by a quarter of the mean edge length) stay valid until, after a common
/// translation, some vertex has moved by an eighth of it from where the list was built. A check is then linear in the faces. Faces
/// with collinear vertices have no plane for the triangle predicates and are not tested.
class Self_intersection_guard {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Point = Kernel::Point_3;

public:
  using Face_pair = std::pair<int, int>;  ///< face indices, first < second

  Self_intersection_guard(const Vertex_matrix& X, const Face_matrix& F) : faces_(F) {
    if (F.rows() > 0 && (F.minCoeff() < 0 || F.maxCoeff() >= X.rows()))
      throw Invalid_input("self-intersection guard: a face index is out of range");
    classify_neighbours(X.rows());
    double length = 0;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) length += (X.row(F(f, k)) - X.row(F(f, (k + 1) % 3))).norm();
    padding_ = F.rows() > 0 ? 0.25 * length / double(3 * F.rows()) : 0;
    tolerated_ = pairs_at(X);
  }

  /// Number of face pairs intersecting at construction.
  std::size_t initial_intersections() const { return initial_count_; }
  /// The face pairs intersecting at the last accepted state (at first, construction's).
  const std::vector<Face_pair>& tolerated_pairs() const { return tolerated_; }

  /// True if X has an intersecting face pair that is not tolerated; `new_pairs()` lists them.
  bool creates_new_intersection(const Vertex_matrix& X) {
    checked_ = pairs_at(X);
    new_pairs_.clear();
    std::set_difference(checked_.begin(), checked_.end(), tolerated_.begin(), tolerated_.end(),
                        std::back_inserter(new_pairs_));
    return !new_pairs_.empty();
  }
  const std::vector<Face_pair>& new_pairs() const { return new_pairs_; }

  /// Accepts the state last checked: from now on only the pairs intersecting there are
  /// tolerated, so that a pair the flow has separated cannot intersect again.
  void accept_last_checked() { tolerated_.swap(checked_); }

  /// Every intersecting face pair of (X, F), sorted, by the same rules.
  static std::vector<Face_pair> intersecting_pairs(const Vertex_matrix& X, const Face_matrix& F) {
    return Self_intersection_guard(X, F).tolerated_;
  }
  /// The intersecting face pairs of (X, F) that are not in `before` (sorted, as above).
  static std::vector<Face_pair> created_pairs(const Vertex_matrix& X, const Face_matrix& F,
                                              const std::vector<Face_pair>& before) {
    const std::vector<Face_pair> pairs = intersecting_pairs(X, F);
    std::vector<Face_pair> created;
    std::set_difference(pairs.begin(), pairs.end(), before.begin(), before.end(), std::back_inserter(created));
    return created;
  }

private:
  struct Edge_neighbours { int f, g, u, v, a, b; };  // shared edge uv, opposite vertices a (f), b (g)
  struct Vertex_neighbours { int f, g, v; };          // share vertex v only

  void classify_neighbours(Eigen::Index vertices) {
    std::vector<std::vector<int>> incident(static_cast<std::size_t>(vertices));
    for (Eigen::Index f = 0; f < faces_.rows(); ++f)
      for (int k = 0; k < 3; ++k) incident[std::size_t(faces_(f, k))].push_back(int(f));
    for (std::size_t v = 0; v < incident.size(); ++v) {
      const std::vector<int>& around = incident[v];
      for (std::size_t i = 0; i < around.size(); ++i)
        for (std::size_t j = i + 1; j < around.size(); ++j) {
          const int f = std::min(around[i], around[j]), g = std::max(around[i], around[j]);
          const int shared = shared_vertices(f, g);
          if (shared == 1) {
            vertex_neighbours_.push_back({f, g, int(v)});
          } else if (shared == 2 && int(v) == lowest_shared_vertex(f, g)) {  // once per edge
            Edge_neighbours e{f, g, -1, -1, -1, -1};
            for (int k = 0; k < 3; ++k) {
              const int w = faces_(f, k);
              if (!has_vertex(g, w)) e.a = w;
              else (e.u < 0 ? e.u : e.v) = w;
            }
            for (int k = 0; k < 3; ++k)
              if (!has_vertex(f, faces_(g, k))) e.b = faces_(g, k);
            edge_neighbours_.push_back(e);
          } else if (shared == 3) {
            throw Invalid_input("self-intersection guard: two faces have the same three vertices");
          }
        }
    }
  }
  bool has_vertex(int f, int v) const {
    return faces_(f, 0) == v || faces_(f, 1) == v || faces_(f, 2) == v;
  }
  int shared_vertices(int f, int g) const {
    return int(has_vertex(g, faces_(f, 0))) + int(has_vertex(g, faces_(f, 1))) + int(has_vertex(g, faces_(f, 2)));
  }
  int lowest_shared_vertex(int f, int g) const {
    int lowest = -1;
    for (int k = 0; k < 3; ++k)
      if (has_vertex(g, faces_(f, k)) && (lowest < 0 || faces_(f, k) < lowest)) lowest = faces_(f, k);
    return lowest;
  }

  // Pairs of faces sharing no vertex whose boxes, padded by `padding_`, overlap at `X`.
  void find_candidates(const Vertex_matrix& X) {
    using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, int>;
    std::vector<Box> boxes;
    boxes.reserve(std::size_t(faces_.rows()));
    for (Eigen::Index f = 0; f < faces_.rows(); ++f) {
      Eigen::RowVector3d lo = X.row(faces_(f, 0)), hi = lo;
      for (int k = 1; k < 3; ++k) {
        lo = lo.cwiseMin(X.row(faces_(f, k)));
        hi = hi.cwiseMax(X.row(faces_(f, k)));
      }
      double l[3] = {lo(0) - padding_, lo(1) - padding_, lo(2) - padding_};
      double h[3] = {hi(0) + padding_, hi(1) + padding_, hi(2) + padding_};
      boxes.emplace_back(l, h, int(f));
    }
    std::vector<const Box*> pointers;  // the search permutes these instead of the boxes
    pointers.reserve(boxes.size());
    for (const Box& b : boxes) pointers.push_back(&b);
    candidates_.clear();
    CGAL::box_self_intersection_d<CGAL::Sequential_tag>(
        pointers.begin(), pointers.end(),
        [&](const Box* p, const Box* q) {
          const int f = std::min(p->info(), q->info()), g = std::max(p->info(), q->info());
          if (shared_vertices(f, g) == 0) candidates_.emplace_back(f, g);
        },
        std::ptrdiff_t(2000));
    candidates_at_ = X;
  }

  // Whether the candidates found at `candidates_at_` still hold every pair that can meet at X:
  // after a common translation, no vertex has moved by half the padding.
  bool candidates_hold(const Vertex_matrix& X) const {
    if (candidates_at_.rows() != X.rows()) return false;
    if (X.rows() == 0) return true;
    const Vertex_matrix moved = X - candidates_at_;
    const Eigen::RowVector3d shift = 0.5 * (moved.colwise().minCoeff() + moved.colwise().maxCoeff());
    return (moved.rowwise() - shift).rowwise().squaredNorm().maxCoeff() < 0.25 * padding_ * padding_;
  }

  std::vector<Face_pair> pairs_at(const Vertex_matrix& X) {
    if (!candidates_hold(X)) find_candidates(X);
    std::vector<Point> p(static_cast<std::size_t>(X.rows()));
    for (Eigen::Index i = 0; i < X.rows(); ++i) p[std::size_t(i)] = Point(X(i, 0), X(i, 1), X(i, 2));
    auto triangle = [&](int f) {
      return Kernel::Triangle_3(p[std::size_t(faces_(f, 0))], p[std::size_t(faces_(f, 1))], p[std::size_t(faces_(f, 2))]);
    };
    std::vector<char> flat(static_cast<std::size_t>(faces_.rows()));
    for (Eigen::Index f = 0; f < faces_.rows(); ++f)
      flat[std::size_t(f)] = CGAL::collinear(p[std::size_t(faces_(f, 0))], p[std::size_t(faces_(f, 1))],
                                             p[std::size_t(faces_(f, 2))]);
    auto testable = [&](int f, int g) { return !flat[std::size_t(f)] && !flat[std::size_t(g)]; };
    std::vector<Face_pair> pairs;
    for (const Edge_neighbours& e : edge_neighbours_) {
      const Point &u = p[std::size_t(e.u)], &v = p[std::size_t(e.v)], &a = p[std::size_t(e.a)], &b = p[std::size_t(e.b)];
      if (testable(e.f, e.g) && CGAL::coplanar(u, v, a, b) && CGAL::coplanar_orientation(u, v, a, b) == CGAL::POSITIVE)
        pairs.emplace_back(e.f, e.g);
    }
    for (const Vertex_neighbours& n : vertex_neighbours_) {
      if (testable(n.f, n.g) && (CGAL::do_intersect(triangle(n.f), opposite_edge(p, n.g, n.v)) ||
                                 CGAL::do_intersect(triangle(n.g), opposite_edge(p, n.f, n.v))))
        pairs.emplace_back(n.f, n.g);
    }
    std::vector<Eigen::Array<double, 1, 6>> box(static_cast<std::size_t>(faces_.rows()));  // -lo, hi
    for (Eigen::Index f = 0; f < faces_.rows(); ++f) {
      Eigen::Array<double, 1, 6>& b = box[std::size_t(f)];
      b << -X.row(faces_(f, 0)).array(), X.row(faces_(f, 0)).array();
      for (int k = 1; k < 3; ++k) {
        Eigen::Array<double, 1, 6> c;
        c << -X.row(faces_(f, k)).array(), X.row(faces_(f, k)).array();
        b = b.max(c);
      }
    }
    auto boxes_overlap = [&](int f, int g) {  // exact: comparisons of the coordinates themselves
      const Eigen::Array<double, 1, 6>&a = box[std::size_t(f)], &b = box[std::size_t(g)];
      return -a(0) <= b(3) && -b(0) <= a(3) && -a(1) <= b(4) && -b(1) <= a(4) && -a(2) <= b(5) && -b(2) <= a(5);
    };
    for (const Face_pair& c : candidates_)
      if (boxes_overlap(c.first, c.second) && testable(c.first, c.second) &&
          CGAL::do_intersect(triangle(c.first), triangle(c.second)))
        pairs.push_back(c);
    std::sort(pairs.begin(), pairs.end());
    if (initial_count_ == std::size_t(-1)) initial_count_ = pairs.size();
    return pairs;
  }
  Kernel::Segment_3 opposite_edge(const std::vector<Point>& p, int f, int v) const {
    std::array<int, 2> others;
    int n = 0;
    for (int k = 0; k < 3; ++k)
      if (faces_(f, k) != v) others[std::size_t(n++)] = faces_(f, k);
    return Kernel::Segment_3(p[std::size_t(others[0])], p[std::size_t(others[1])]);
  }

  Face_matrix faces_;
  std::vector<Edge_neighbours> edge_neighbours_;
  std::vector<Vertex_neighbours> vertex_neighbours_;
  std::vector<Face_pair> candidates_;
  Vertex_matrix candidates_at_;
  double padding_ = 0;
  std::size_t initial_count_ = std::size_t(-1);
  std::vector<Face_pair> tolerated_, checked_, new_pairs_;
};

}  // namespace internal
}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
