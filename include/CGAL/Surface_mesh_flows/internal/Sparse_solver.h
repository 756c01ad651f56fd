// SPDX-License-Identifier: LGPL-3.0-or-later
// Factor-once, solve-many wrapper over a CGAL sparse solver traits object, for P x 3 right-hand
// sides solved column by column.
#ifndef CGAL_SURFACE_MESH_FLOWS_INTERNAL_SPARSE_SOLVER_H
#define CGAL_SURFACE_MESH_FLOWS_INTERNAL_SPARSE_SOLVER_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>
#include <CGAL/Surface_mesh_flows/internal/Sparse_cholesky.h>

#include <CGAL/Eigen_solver_traits.h>

#include <Eigen/IterativeLinearSolvers>

#include <algorithm>
#include <memory>

namespace CGAL {
namespace Surface_mesh_flows {
namespace internal {

/// The default solver for the symmetric positive-definite systems of the package (`Sparse_cholesky`:
/// SimplicialLDLT with the better of Eigen's and CHOLMOD's orderings; the pattern analyzed once per mesh).
using Default_symmetric_solver = CGAL::Eigen_solver_traits<Sparse_cholesky>;
/// The default solver for the explicit non-symmetric systems (Id + dt G A) of priors with an
/// `inverse_matrix()` and no `normal_correction()` (the volume-controlled prior has one, and is
/// solved on its normal components instead): identity plus a step-scaled Laplacian-like term,
/// diagonally dominant for fairing steps, so Jacobi-preconditioned BiCGSTAB is far cheaper than
/// a sparse LU or an ILUT factorization.
/// The iteration starts from the right-hand side, the solution of the identity part (for a
/// fairing step the new positions are close to the old ones, which are the right-hand side up
/// to a step-scaled term). A model of CGAL's `SparseLinearAlgebraWithFactorTraits_d`, written
/// here because CGAL's `Eigen_solver_traits<BiCGSTAB>` has no `factor()`.
class Default_general_solver {
public:
  using Matrix = CGAL::Eigen_sparse_matrix<double>;
  using Vector = CGAL::Eigen_vector<double>;
  using NT = double;

  /// \param tolerance the relative residual |b - A x| / |b| the iteration stops at
  explicit Default_general_solver(double tolerance = 1e-13) : solver_(std::make_shared<Solver>()) {
    solver_->setTolerance(tolerance);
  }

  bool factor(const Matrix& A, NT& D) {
    D = 1;
    solver_->compute(A.eigen_object());
    return solver_->info() == Eigen::Success;
  }
  bool linear_solver(const Vector& B, Vector& X) {
    X = solver_->solveWithGuess(B, B);
    return solver_->info() == Eigen::Success || solver_->error() < std::max(1e-9, solver_->tolerance());
  }
  bool linear_solver(const Matrix& A, const Vector& B, Vector& X, NT& D) {
    return factor(A, D) && linear_solver(B, X);
  }

private:
  using Solver = Eigen::BiCGSTAB<Matrix::EigenType, Eigen::DiagonalPreconditioner<double>>;
  std::shared_ptr<Solver> solver_;  // Eigen solvers are not copyable; traits objects are
};

template <class SolverTraits>
class Factored_matrix {
public:
  explicit Factored_matrix(SolverTraits solver = SolverTraits()) : solver_(std::move(solver)) {}

  /// Factors A (kept alive here, as the traits keep a pointer to it). Returns false on failure.
  bool factor(const Sparse_matrix& A) {
    matrix_ = std::make_unique<typename SolverTraits::Matrix>(static_cast<int>(A.rows()),
                                                              static_cast<int>(A.cols()));
    matrix_->eigen_object() = A;
    double D = 1;
    factored_ = solver_.factor(*matrix_, D);
    return factored_;
  }
  bool factored() const { return factored_; }

  /// Solves A X = B for each column of B (any number of columns, column-major or not).
  template <class Dense>
  bool solve(const Dense& B, Dense& X) {
    X.resize(B.rows(), B.cols());
    typename SolverTraits::Vector b(static_cast<int>(B.rows())), x(static_cast<int>(B.rows()));
    for (Eigen::Index c = 0; c < B.cols(); ++c) {
      for (Eigen::Index i = 0; i < B.rows(); ++i) b[i] = B(i, c);
      if (!solver_.linear_solver(b, x)) return false;
      for (Eigen::Index i = 0; i < B.rows(); ++i) X(i, c) = x[i];
    }
    return X.allFinite();
  }

private:
  SolverTraits solver_;
  std::unique_ptr<typename SolverTraits::Matrix> matrix_;
  bool factored_ = false;
};

}  // namespace internal
}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
