// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_QUASI_RIGID_PRIOR_H
#define CGAL_SURFACE_MESH_FLOWS_QUASI_RIGID_PRIOR_H

#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>
#include <CGAL/Surface_mesh_flows/Rigid_motion_projections.h>

#include <Eigen/Geometry>

namespace CGAL {
namespace Surface_mesh_flows {

/// Penalties of the quasi-rigid prior; a penalty < 1 makes that motion cheaper (favoured).
struct Quasi_rigid_penalties {
  double translation = 1e-3;  ///< lambda_T (the text uses 5e-3 .. 5e-4)
  double rotation = 1e-3;     ///< lambda_R
  double scaling = 1e-3;      ///< lambda_S
};

/// Quasi-rigid prior (SPEC 2.1, text 3.4.3.1): L = lT Pi_T + lR Pi_R + lS Pi_S + Pi_N, so
///   L^-1 = Id + (1-lT)/lT Pi_T + (1-lR)/lR Pi_R + (1-lS)/lS Pi_S           (3.15)
/// and the flow velocity is L^-1 M^-1 dE/dX: translations, rotations and scalings move
/// 1/lambda times faster than non-rigid motion. A model of `FlowPrior` without a sparse
/// matrix (implicit steps run matrix-free). O(P) per application.
class Quasi_rigid_prior {
public:
  explicit Quasi_rigid_prior(Quasi_rigid_penalties penalties = {}) : penalties_(penalties) {
    if (!(penalties.translation > 0 && penalties.rotation > 0 && penalties.scaling > 0))
      throw Invalid_input("quasi-rigid prior: penalties must be positive");
  }

  void update(const Discrete_geometry& g) { projections_.reset(g.positions(), g.mass()); }

  /// out = L^-1 M^-1 dE
  void apply_inverse(const Discrete_geometry& g, const Vertex_matrix& dE, Vertex_matrix& out) const {
    const Vertex_matrix v = g.mass().cwiseInverse().asDiagonal() * dE;
    out = combine(v, 1.0 / penalties_.translation, 1.0 / penalties_.rotation,
                  1.0 / penalties_.scaling);
  }
  /// out = M L v
  void apply(const Discrete_geometry& g, const Vertex_matrix& v, Vertex_matrix& out) const {
    out = g.mass().asDiagonal() *
          combine(v, penalties_.translation, penalties_.rotation, penalties_.scaling);
  }

  /// X' for the velocity v over dt, with the rigid part of v applied exactly: with v = t +
  /// omega x r + s r + n (the projections of the last update, r = x - c),
  ///   x'_i = c - dt t + Rot(-dt omega) (1 - dt s) r_i - dt n_i
  /// which agrees with X - dt v to first order in dt, so the flow is unchanged for small steps
  /// but large rotations do not inflate the shape.
  void move(const Vertex_matrix& X, const Vertex_matrix& v, double dt, Vertex_matrix& out) const {
    const Eigen::RowVector3d t = projections_.translation_of(v);
    const Eigen::RowVector3d omega = projections_.angular_velocity_of(v);
    const double s = projections_.scaling_rate_of(v);
    const Vertex_matrix n = v - projections_.translation_field(t) -
                            projections_.rotation_field(omega) - projections_.scaling_field(s);
    const double angle = omega.norm() * dt;
    const Eigen::Matrix3d rotation =
        angle > 0 ? Eigen::AngleAxisd(-angle, omega.transpose() / omega.norm()).toRotationMatrix()
                  : Eigen::Matrix3d::Identity();
    const Eigen::RowVector3d& c = projections_.center();
    out = ((1 - dt * s) * (X.rowwise() - c)) * rotation.transpose();
    out.rowwise() += c - dt * t;
    out -= dt * n;
  }

  const Rigid_motion_projections& projections() const { return projections_; }
  const Quasi_rigid_penalties& penalties() const { return penalties_; }

private:
  // v + (cT-1) Pi_T v + (cR-1) Pi_R v + (cS-1) Pi_S v
  Vertex_matrix combine(const Vertex_matrix& v, double cT, double cR, double cS) const {
    return v + (cT - 1) * projections_.translation(v) + (cR - 1) * projections_.rotation(v) +
           (cS - 1) * projections_.scaling(v);
  }

  Quasi_rigid_penalties penalties_;
  Rigid_motion_projections projections_;
};

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
