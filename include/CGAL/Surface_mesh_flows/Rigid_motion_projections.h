// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_RIGID_MOTION_PROJECTIONS_H
#define CGAL_SURFACE_MESH_FLOWS_RIGID_MOTION_PROJECTIONS_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>

#include <Eigen/Dense>

namespace CGAL {
namespace Surface_mesh_flows {

/// Weighted L2-orthogonal projections of a vertex field v (P x 3) onto infinitesimal
/// translations, rotations about the weighted centroid c, and uniform scalings about c
/// (SPEC 2.1, text eq. 3.13-3.15). With weights w_i (the lumped masses, possibly times part
/// weights) and r_i = x_i - c, c = sum w_i x_i / sum w_i:
///   (Pi_T v)_i = sum_j w_j v_j / sum_j w_j
///   (Pi_R v)_i = (I^-1 W) x r_i,  I = sum_j w_j (|r_j|^2 Id - r_j r_j^T),  W = sum_j w_j r_j x v_j
///   (Pi_S v)_i = [sum_j w_j v_j . r_j / sum_j w_j |r_j|^2] r_i
/// The three are mutually orthogonal and idempotent in <u,v> = sum_i w_i u_i . v_i. Vertices
/// with w_i = 0 get the zero field. A singular inertia (collinear points) is pseudo-inverted.
/// Each application is O(P).
class Rigid_motion_projections {
public:
  Rigid_motion_projections() = default;

  Rigid_motion_projections(const Vertex_matrix& X, const Vector& weights) { reset(X, weights); }

  void reset(const Vertex_matrix& X, const Vector& weights) {
    weights_ = weights;
    total_weight_ = weights.sum();
    if (!(total_weight_ > 0)) throw Invalid_input("rigid projections: weights sum to zero");
    center_ = (weights.transpose() * X) / total_weight_;
    R_ = X.rowwise() - center_;
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
    double second_moment = 0;
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
      const Eigen::Vector3d r = R_.row(i).transpose();
      inertia += weights_(i) * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
      second_moment += weights_(i) * r.squaredNorm();
    }
    second_moment_ = second_moment;
    inertia_inverse_ = inertia.completeOrthogonalDecomposition().pseudoInverse();
  }

  const Eigen::RowVector3d& center() const { return center_; }

  /// Mean velocity t: Pi_T v = t on every weighted vertex.
  Eigen::RowVector3d translation_of(const Vertex_matrix& v) const {
    return (weights_.transpose() * v) / total_weight_;
  }
  /// Angular velocity omega with Pi_R v = omega x r.
  Eigen::RowVector3d angular_velocity_of(const Vertex_matrix& v) const {
    Eigen::Vector3d W = Eigen::Vector3d::Zero();
    for (Eigen::Index i = 0; i < v.rows(); ++i)
      W += weights_(i) * R_.row(i).transpose().cross(v.row(i).transpose());
    return (inertia_inverse_ * W).transpose();
  }
  /// Scaling rate s with Pi_S v = s r.
  double scaling_rate_of(const Vertex_matrix& v) const {
    if (!(second_moment_ > 0)) return 0;
    double s = 0;
    for (Eigen::Index i = 0; i < v.rows(); ++i) s += weights_(i) * v.row(i).dot(R_.row(i));
    return s / second_moment_;
  }

  Vertex_matrix translation_field(const Eigen::RowVector3d& t) const {
    Vertex_matrix out(R_.rows(), 3);
    for (Eigen::Index i = 0; i < R_.rows(); ++i)
      out.row(i) = weights_(i) != 0 ? t : Eigen::RowVector3d::Zero();
    return out;
  }
  Vertex_matrix rotation_field(const Eigen::RowVector3d& omega) const {
    Vertex_matrix out(R_.rows(), 3);
    for (Eigen::Index i = 0; i < R_.rows(); ++i)
      out.row(i) = weights_(i) != 0 ? omega.cross(R_.row(i)) : Eigen::RowVector3d::Zero();
    return out;
  }
  Vertex_matrix scaling_field(double s) const {
    Vertex_matrix out(R_.rows(), 3);
    for (Eigen::Index i = 0; i < R_.rows(); ++i)
      out.row(i) = weights_(i) != 0 ? Eigen::RowVector3d(s * R_.row(i)) : Eigen::RowVector3d::Zero();
    return out;
  }

  Vertex_matrix translation(const Vertex_matrix& v) const { return translation_field(translation_of(v)); }
  Vertex_matrix rotation(const Vertex_matrix& v) const { return rotation_field(angular_velocity_of(v)); }
  Vertex_matrix scaling(const Vertex_matrix& v) const { return scaling_field(scaling_rate_of(v)); }
  /// Pi_T + Pi_R: the projection onto rigid motions.
  Vertex_matrix rigid(const Vertex_matrix& v) const { return translation(v) + rotation(v); }

private:
  Vector weights_;
  double total_weight_ = 0;
  double second_moment_ = 0;
  Eigen::RowVector3d center_ = Eigen::RowVector3d::Zero();
  Vertex_matrix R_;
  Eigen::Matrix3d inertia_inverse_ = Eigen::Matrix3d::Zero();
};

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
