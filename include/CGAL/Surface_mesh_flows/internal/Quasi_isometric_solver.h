// SPDX-License-Identifier: LGPL-3.0-or-later
// The iterative solver of the text for the quasi-isometric prior's coupled 3P x 3P system.
#ifndef CGAL_SURFACE_MESH_FLOWS_INTERNAL_QUASI_ISOMETRIC_SOLVER_H
#define CGAL_SURFACE_MESH_FLOWS_INTERNAL_QUASI_ISOMETRIC_SOLVER_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>

#include <Eigen/IterativeLinearSolvers>

namespace CGAL {
namespace Surface_mesh_flows {
namespace internal {

/// Conjugate gradients preconditioned by an incomplete Cholesky factorization (the PCG of
/// SPEC 2.3), relative residual 1e-11, as an Eigen sparse solver (analyzePattern, factorize,
/// solve). ML = M + l_iso W is SPD but far from diagonally dominant (W has the rigid motions
/// in its kernel), so a Jacobi preconditioner needs many more iterations.
class Quasi_isometric_solver
    : public Eigen::ConjugateGradient<Sparse_matrix, Eigen::Lower | Eigen::Upper, Eigen::IncompleteCholesky<double>> {
public:
  Quasi_isometric_solver() { setTolerance(1e-11); }
};

}  // namespace internal
}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
