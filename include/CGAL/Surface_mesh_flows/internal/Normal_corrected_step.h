// SPDX-License-Identifier: LGPL-3.0-or-later
// Implicit steps of a prior whose inverse is the mass inverse with a correction of the normal
// components, G = M^-1 - c N K N^T (N the unit vertex normals, K sparse P x P): the
// volume-controlled prior of SPEC 2.6. The 3P x 3P step (Id + dt G A) X' = X - dt G B is
// reduced to P unknowns, y = N^T (A X' + B), the normal components of the new gradient:
//   H = M + dt A,   X0 = H^-1 (M X - dt B)                  (the plain implicit step)
//   (I - dt c N^T A H^-1 M N K) y = N^T (A X0 + B)           (GMRES)
//   X' = X0 + dt c H^-1 M N K y
// Each GMRES product costs three back-substitutions with H's Cholesky factor. Why: H carries
// all the stiffness (cotangent weights of badly shaped triangles), and its factor takes it
// exactly, so the reduced system converges in a number of products that hardly depends on the
// mesh, where Jacobi-BiCGSTAB on the 3P system took from seconds to minutes on meshes of one size.
#ifndef CGAL_SURFACE_MESH_FLOWS_INTERNAL_NORMAL_CORRECTED_STEP_H
#define CGAL_SURFACE_MESH_FLOWS_INTERNAL_NORMAL_CORRECTED_STEP_H

#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>
#include <CGAL/Surface_mesh_flows/internal/Sparse_cholesky.h>
#include <CGAL/Surface_mesh_flows/internal/restarted_gmres.h>

#include <algorithm>

namespace CGAL {
namespace Surface_mesh_flows {
namespace internal {

class Normal_corrected_step {
public:
  static constexpr double accepted_residual = 1e-10;

  /// Solves the step at the geometry `g` (whose positions are X) for `weight` c and `averaging`
  /// K to the relative residual `tolerance` of the reduced system. False when the factorization
  /// fails or the iteration ends above the tolerance; rounding stalls it near 1e-13 on meshes of
  /// 10K vertices, so a residual of `accepted_residual` is accepted whatever the tolerance.
  bool solve(const Discrete_geometry& g, const Sparse_matrix& A, const Vertex_matrix& B, double dt, double weight,
             const Sparse_matrix& averaging, double tolerance, int max_products, Vertex_matrix& X_new) {
    const Vector& M = g.mass();
    const Vertex_matrix& N = g.vertex_normals();
    Sparse_matrix H = dt * A;
    for (Eigen::Index i = 0; i < H.rows(); ++i) H.coeffRef(i, i) += M(i);
    cholesky_.compute(H);
    if (cholesky_.info() != Eigen::Success) return false;
    const Vertex_matrix X0 = cholesky_.solve(Vertex_matrix(M.asDiagonal() * g.positions() - dt * B));
    // dt c H^-1 M N K y, the correction of X0 by the normal components y
    auto correction = [&](const Vector& y) {
      const Vector scaled = dt * weight * M.cwiseProduct(averaging * y);
      return Vertex_matrix(cholesky_.solve(Vertex_matrix(scaled.asDiagonal() * N)));
    };
    auto normal_part = [&](const Vertex_matrix& V) { return Vector((N.array() * V.array()).rowwise().sum()); };
    const Vector rhs = normal_part(A * X0 + B);
    Vector y = Vector::Zero(rhs.size());
    const double residual = restarted_gmres(
        [&](const Vector& v) { return Vector(v - normal_part(A * correction(v))); }, rhs, y, tolerance, max_products);
    if (!(residual <= std::max(tolerance, accepted_residual))) return false;
    X_new = X0 + correction(y);
    return X_new.allFinite();
  }

private:
  Sparse_cholesky cholesky_;  // the analysis is reused while A's pattern stays
};

}  // namespace internal
}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
