// SPDX-License-Identifier: LGPL-3.0-or-later
// The projection plane of a vertex's 1-ring used by the pyramid coordinates (SPEC 4).
#ifndef CGAL_SURFACE_MESH_MATCHING_INTERNAL_PROJECTED_RING_H
#define CGAL_SURFACE_MESH_MATCHING_INTERNAL_PROJECTED_RING_H

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

namespace CGAL {
namespace Surface_mesh_matching {
namespace internal {

// A ring v_0..v_{k-1} with its barycentre p_b, the unit area-weighted normal n of the fan
// (v_i, v_{i+1}, p_b) (zero when the fan is degenerate), and the ring projected onto the plane
// through p_b with normal n, both in 3D and in 2D coordinates of an orthonormal basis (e1, e2)
// of the plane with e1 x e2 = n.
class Projected_ring {
public:
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Point_2 = Kernel::Point_2;

  Projected_ring() = default;
  explicit Projected_ring(const std::vector<Eigen::RowVector3d>& ring) { assign(ring); }

  // Recomputes everything for `ring`, which must outlive the use of this object; reuses the
  // storage of the previous ring.
  void assign(const std::vector<Eigen::RowVector3d>& ring) {
    ring_ = &ring;
    const std::size_t k = ring.size();
    barycentre_ = Eigen::RowVector3d::Zero();
    for (const auto& p : ring) barycentre_ += p;
    barycentre_ /= static_cast<double>(k);
    Eigen::RowVector3d fan_normal = Eigen::RowVector3d::Zero();
    for (std::size_t i = 0; i < k; ++i)
      fan_normal += (ring[i] - barycentre_).cross(ring[(i + 1) % k] - barycentre_);
    const double length = fan_normal.norm();
    if (length > 0) {
      normal_ = fan_normal / length;
      e1_ = normal_.unitOrthogonal();
      e2_ = normal_.cross(e1_);
    } else {
      normal_ = e1_ = e2_ = Eigen::RowVector3d::Zero();
    }
    points_.clear();
    for (const auto& p : ring) points_.push_back(project(p));
  }

  const Eigen::RowVector3d& normal() const { return normal_; }
  const std::vector<Point_2>& points() const { return points_; }

  // Plane coordinates of the projection of p.
  Point_2 project(const Eigen::RowVector3d& p) const {
    const Eigen::RowVector3d d = p - barycentre_;
    return Point_2(d.dot(e1_), d.dot(e2_));
  }
  // The projection of p onto the plane, in space.
  Eigen::RowVector3d project_in_space(const Eigen::RowVector3d& p) const {
    return p - (p - barycentre_).dot(normal_) * normal_;
  }
  Eigen::RowVector3d projected_vertex(std::size_t i) const { return project_in_space((*ring_)[i]); }

  // l = (1/k) sum_i |v'_i - q| for a point q of the plane.
  double mean_distance_to(const Eigen::RowVector3d& q) const {
    double sum = 0;
    for (std::size_t i = 0; i < ring_->size(); ++i) sum += (projected_vertex(i) - q).norm();
    return sum / static_cast<double>(ring_->size());
  }

  // Every fan triangle (q, v'_i, v'_{i+1}) turns strictly counter-clockwise.
  bool is_star_shaped_around(const Point_2& q) const {
    const std::size_t k = points_.size();
    if (k < 3 || normal_.isZero(0)) return false;
    for (std::size_t i = 0; i < k; ++i)
      if (CGAL::orientation(q, points_[i], points_[(i + 1) % k]) != CGAL::LEFT_TURN) return false;
    return true;
  }

  // Every triangle (v'_i, v'_j, v'_{j+1}) with j, j+1 != i turns strictly counter-clockwise:
  // the ring stays a valid planar fan when its centre moves onto ring vertex i.
  bool is_star_shaped_around_vertex(std::size_t i) const {
    const std::size_t k = points_.size();
    if (k < 3 || normal_.isZero(0)) return false;
    for (std::size_t j = 0; j < k; ++j) {
      const std::size_t next = (j + 1) % k;
      if (j == i || next == i) continue;
      if (CGAL::orientation(points_[i], points_[j], points_[next]) != CGAL::LEFT_TURN) return false;
    }
    return true;
  }

private:
  const std::vector<Eigen::RowVector3d>* ring_ = nullptr;
  Eigen::RowVector3d barycentre_, normal_, e1_, e2_;
  std::vector<Point_2> points_;
};

}  // namespace internal
}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
