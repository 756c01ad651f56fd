// SPDX-License-Identifier: LGPL-3.0-or-later
// Refuses positions that create self-intersections the mesh did not have: exact predicates on
// the face pairs that can meet, a list kept while no vertex moves far.
#ifndef CGAL_SURFACE_MESH_FLOWS_INTERNAL_SELF_INTERSECTION_GUARD_H
#define CGAL_SURFACE_MESH_FLOWS_INTERNAL_SELF_INTERSECTION_GUARD_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>
#include <CGAL/Surface_mesh_flows/internal/parallel_for.h>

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
/// pairs (boxes padded by a quarter of the mean edge length, or by what a step moves) stay valid
/// until, after a common translation, some vertex has moved by half the padding from where the
/// list was built. A check is then linear in the faces. Faces with collinear vertices have no
/// plane for the triangle predicates and are not tested.
/// The pairs sharing a vertex v (or an edge at v) are tested only where v's fan is not
/// certified embedded: its faces projected onto the plane normal to v's mean face normal all
/// turn positively about v, by angles summing to one turn (a closed fan) or less (an open one),
/// so no two of them meet beyond their shared edges; most fans of a smooth state pass, and this
/// is what makes a check a fraction of the exact tests of every neighbour pair.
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
    accepted_at_ = X;
  }

  /// Number of face pairs intersecting at construction.
  std::size_t initial_intersections() const { return initial_count_; }
  /// The face pairs intersecting at the last accepted state (at first, construction's).
  const std::vector<Face_pair>& tolerated_pairs() const { return tolerated_; }

  /// True if X has an intersecting face pair that is not tolerated; `new_pairs()` lists them.
  bool creates_new_intersection(const Vertex_matrix& X) {
    checked_ = pairs_at(X);
    checked_at_ = X;
    new_pairs_.clear();
    std::set_difference(checked_.begin(), checked_.end(), tolerated_.begin(), tolerated_.end(),
                        std::back_inserter(new_pairs_));
    return !new_pairs_.empty();
  }
  const std::vector<Face_pair>& new_pairs() const { return new_pairs_; }

  /// Accepts the state last checked: from now on only the pairs intersecting there are
  /// tolerated, so that a pair the flow has separated cannot intersect again.
  void accept_last_checked() {
    tolerated_.swap(checked_);
    accepted_at_.swap(checked_at_);
  }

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
  struct Candidate { int f, g; };                     // share no vertex

  void classify_neighbours(Eigen::Index vertices) {
    std::vector<std::vector<int>> incident(static_cast<std::size_t>(vertices));
    for (Eigen::Index f = 0; f < faces_.rows(); ++f)
      for (int k = 0; k < 3; ++k) incident[std::size_t(faces_(f, k))].push_back(int(f));
    fan_start_.assign(1, 0);
    closed_fan_.assign(std::size_t(vertices), 0);
    for (std::size_t v = 0; v < incident.size(); ++v) {
      std::vector<int> around;  // v's neighbours, each once per incident face
      for (int f : incident[v])
        for (int k = 0; k < 3; ++k)
          if (faces_(f, k) == int(v)) {
            fan_.push_back({faces_(f, (k + 1) % 3), faces_(f, (k + 2) % 3)});
            around.push_back(faces_(f, (k + 1) % 3));
            around.push_back(faces_(f, (k + 2) % 3));
          }
      std::sort(around.begin(), around.end());
      // closed: each neighbour on two of v's faces, i.e. as many neighbours as faces
      closed_fan_[v] = !incident[v].empty() &&
                       std::size_t(std::unique(around.begin(), around.end()) - around.begin()) == incident[v].size();
      fan_start_.push_back(fan_.size());
    }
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

  // Pairs of faces sharing no vertex whose boxes, padded by `padding`, overlap at `X`.
  void find_candidates(const Vertex_matrix& X, double padding) {
    using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, int>;
    std::vector<Box> boxes;
    boxes.reserve(std::size_t(faces_.rows()));
    for (Eigen::Index f = 0; f < faces_.rows(); ++f) {
      Eigen::RowVector3d lo = X.row(faces_(f, 0)), hi = lo;
      for (int k = 1; k < 3; ++k) {
        lo = lo.cwiseMin(X.row(faces_(f, k)));
        hi = hi.cwiseMax(X.row(faces_(f, k)));
      }
      double l[3] = {lo(0) - padding, lo(1) - padding, lo(2) - padding};
      double h[3] = {hi(0) + padding, hi(1) + padding, hi(2) + padding};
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
          if (shared_vertices(f, g) == 0) candidates_.push_back({f, g});
        },
        std::ptrdiff_t(2000));
    candidates_at_ = X;
    candidate_padding_ = padding;
  }

  // The largest displacement from B to X after their common translation (the midrange).
  static double relative_displacement(const Vertex_matrix& X, const Vertex_matrix& B) {
    if (X.rows() == 0) return 0;
    const Vertex_matrix moved = X - B;
    const Eigen::RowVector3d shift = 0.5 * (moved.colwise().minCoeff() + moved.colwise().maxCoeff());
    return std::sqrt((moved.rowwise() - shift).rowwise().squaredNorm().maxCoeff());
  }

  // Whether the candidates found at `candidates_at_` still hold every pair that can meet at X:
  // after a common translation, no vertex has moved by half their padding.
  bool candidates_hold(const Vertex_matrix& X) const {
    return candidates_at_.rows() == X.rows() && relative_displacement(X, candidates_at_) < 0.5 * candidate_padding_;
  }

  // A new candidate list for X. Found at the last accepted state with the padding that also
  // covers X, it holds for the step's trials that move less than X from there (the shortened
  // ones; those with constrained vertices mostly, and each check verifies it): one search per
  // step rather than per trial, while the padding stays within two mean edge lengths.
  void renew_candidates(const Vertex_matrix& X) {
    const double moved = accepted_at_.rows() == X.rows() ? relative_displacement(X, accepted_at_) : 0;
    if (accepted_at_.rows() == X.rows() && 2.5 * moved <= 8 * padding_)
      find_candidates(accepted_at_, std::max(padding_, 2.5 * moved));
    else
      find_candidates(X, padding_);
  }

  // Per vertex, whether its fan is certified embedded at X (see the class comment). The signs
  // are trusted beyond a relative margin far above rounding; a fan inside it is tested exactly.
  std::vector<char> embedded_fans(const Vertex_matrix& X) const {
    constexpr double pi = 3.14159265358979323846, margin = 1e-9;
    std::vector<char> embedded(std::size_t(X.rows()), 0);
    parallel_for(embedded.size(), [&](std::size_t vertex) {
      const Eigen::Index v = Eigen::Index(vertex);
      const std::size_t begin = fan_start_[vertex], end = fan_start_[vertex + 1];
      if (begin == end) return;
      Eigen::RowVector3d normal = Eigen::RowVector3d::Zero();
      for (std::size_t k = begin; k < end; ++k)
        normal += (X.row(fan_[k][0]) - X.row(v)).cross(X.row(fan_[k][1]) - X.row(v));
      const double length = normal.norm();
      if (!(length > 0)) return;
      normal /= length;
      double turn = 0;
      bool positive = true;
      for (std::size_t k = begin; k < end && positive; ++k) {
        const Eigen::RowVector3d b = X.row(fan_[k][0]) - X.row(v), c = X.row(fan_[k][1]) - X.row(v);
        const Eigen::RowVector3d pb = b - b.dot(normal) * normal, pc = c - c.dot(normal) * normal;
        const double sine = normal.dot(b.cross(c));
        positive = sine > margin * b.norm() * c.norm();
        turn += std::atan2(sine, pb.dot(pc));
      }
      embedded[vertex] = positive && (closed_fan_[vertex] ? turn < 3 * pi : turn < 2 * pi * (1 - margin));
    });
    return embedded;
  }

  // Every intersecting pair at X, sorted. The tests run concurrently (one flag per pair).
  std::vector<Face_pair> pairs_at(const Vertex_matrix& X) {
    if (!candidates_hold(X)) renew_candidates(X);
    const std::size_t faces = std::size_t(faces_.rows());
    std::vector<Point> p(static_cast<std::size_t>(X.rows()));
    parallel_for(p.size(), [&](std::size_t i) { p[i] = Point(X(Eigen::Index(i), 0), X(Eigen::Index(i), 1), X(Eigen::Index(i), 2)); });
    auto corner = [&](std::size_t f, int k) -> const Point& { return p[std::size_t(faces_(Eigen::Index(f), k))]; };
    auto triangle = [&](int f) { return Kernel::Triangle_3(corner(f, 0), corner(f, 1), corner(f, 2)); };
    std::vector<char> flat(faces);
    std::vector<Eigen::Array<double, 1, 6>> box(faces);  // -lo, hi
    parallel_for(faces, [&](std::size_t f) {
      flat[f] = CGAL::collinear(corner(f, 0), corner(f, 1), corner(f, 2));
      Eigen::Array<double, 1, 6>& b = box[f];
      b << -X.row(faces_(Eigen::Index(f), 0)).array(), X.row(faces_(Eigen::Index(f), 0)).array();
      for (int k = 1; k < 3; ++k) {
        Eigen::Array<double, 1, 6> c;
        c << -X.row(faces_(Eigen::Index(f), k)).array(), X.row(faces_(Eigen::Index(f), k)).array();
        b = b.max(c);
      }
    });
    auto testable = [&](int f, int g) { return !flat[std::size_t(f)] && !flat[std::size_t(g)]; };
    auto boxes_overlap = [&](int f, int g) {  // exact: comparisons of the coordinates themselves
      const Eigen::Array<double, 1, 6>&a = box[std::size_t(f)], &b = box[std::size_t(g)];
      return -a(0) <= b(3) && -b(0) <= a(3) && -a(1) <= b(4) && -b(1) <= a(4) && -a(2) <= b(5) && -b(2) <= a(5);
    };
    const std::vector<char> embedded = embedded_fans(X);
    std::vector<Face_pair> pairs;
    auto collect = [&](const auto& list, const auto& intersects) {
      std::vector<char> hit(list.size());
      parallel_for(list.size(), [&](std::size_t k) { hit[k] = intersects(list[k]); });
      for (std::size_t k = 0; k < list.size(); ++k)
        if (hit[k]) pairs.emplace_back(list[k].f, list[k].g);
    };
    collect(edge_neighbours_, [&](const Edge_neighbours& e) {
      if (embedded[std::size_t(e.u)] || embedded[std::size_t(e.v)]) return false;
      const Point &u = p[std::size_t(e.u)], &v = p[std::size_t(e.v)], &a = p[std::size_t(e.a)], &b = p[std::size_t(e.b)];
      return testable(e.f, e.g) && CGAL::coplanar(u, v, a, b) && CGAL::coplanar_orientation(u, v, a, b) == CGAL::POSITIVE;
    });
    collect(vertex_neighbours_, [&](const Vertex_neighbours& n) {
      return !embedded[std::size_t(n.v)] && testable(n.f, n.g) &&
             (CGAL::do_intersect(triangle(n.f), opposite_edge(p, n.g, n.v)) ||
              CGAL::do_intersect(triangle(n.g), opposite_edge(p, n.f, n.v)));
    });
    collect(candidates_, [&](const Candidate& c) {
      return boxes_overlap(c.f, c.g) && testable(c.f, c.g) && CGAL::do_intersect(triangle(c.f), triangle(c.g));
    });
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
  std::vector<std::array<int, 2>> fan_;  // per vertex v (from fan_start_[v]): its faces as (v, b, c)
  std::vector<std::size_t> fan_start_;
  std::vector<char> closed_fan_;
  std::vector<Candidate> candidates_;
  Vertex_matrix candidates_at_, accepted_at_, checked_at_;
  double padding_ = 0, candidate_padding_ = 0;
  std::size_t initial_count_ = std::size_t(-1);
  std::vector<Face_pair> tolerated_, checked_, new_pairs_;
};

}  // namespace internal
}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
