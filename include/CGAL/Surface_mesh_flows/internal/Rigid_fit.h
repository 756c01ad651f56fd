// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_INTERNAL_RIGID_FIT_H
#define CGAL_SURFACE_MESH_FLOWS_INTERNAL_RIGID_FIT_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>

#include <Eigen/Dense>

namespace CGAL {
namespace Surface_mesh_flows {
namespace internal {

/// The weighted least-squares rigid motion x ~ R (x0 - a) + b (Kabsch: SVD of the 3 x 3
/// weighted covariance, reflection removed). O(N).
struct Rigid_fit {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::RowVector3d from = Eigen::RowVector3d::Zero(), to = Eigen::RowVector3d::Zero();

  Rigid_fit() = default;
  Rigid_fit(const Vertex_matrix& X0, const Vertex_matrix& X, const Vector& w) {
    const double total = w.sum();
    from = (w.transpose() * X0) / total;
    to = (w.transpose() * X) / total;
    const Eigen::Matrix3d H = (X0.rowwise() - from).transpose() * w.asDiagonal() * (X.rowwise() - to);
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
    rotation = svd.matrixV() * D * svd.matrixU().transpose();
  }
  /// R (x0 - a) + b for each row.
  Vertex_matrix operator()(const Vertex_matrix& X0) const {
    Vertex_matrix out = (X0.rowwise() - from) * rotation.transpose();
    out.rowwise() += to;
    return out;
  }
  Eigen::RowVector3d point(const Eigen::RowVector3d& x0) const { return (x0 - from) * rotation.transpose() + to; }
};

}  // namespace internal
}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
