// SPDX-License-Identifier: LGPL-3.0-or-later
// The sparse Cholesky factorization of the package's symmetric positive-definite systems:
// Eigen's SimplicialLDLT on small systems, CHOLMOD's supernodal LLT on large ones when the
// library is linked with CHOLMOD (CGAL_LINKED_WITH_CHOLMOD), the symbolic analysis reused while
// the sparsity pattern stays the same.
#ifndef CGAL_SURFACE_MESH_FLOWS_INTERNAL_SPARSE_CHOLESKY_H
#define CGAL_SURFACE_MESH_FLOWS_INTERNAL_SPARSE_CHOLESKY_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>

#include <Eigen/SparseCholesky>
#ifdef CGAL_LINKED_WITH_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

#include <algorithm>
#include <memory>
#include <vector>

namespace CGAL {
namespace Surface_mesh_flows {
namespace internal {

/// An Eigen-style SPD solver (`analyzePattern`, `factorize`, `compute`, `info`, `solve`).
/// `compute` analyzes the pattern only when it differs from the last one (the flows refactor
/// the same mesh's matrices many times). Below `supernodal_from` unknowns, and always without
/// CHOLMOD, it is Eigen's SimplicialLDLT; from there on CHOLMOD's supernodal LLT, which on the
/// H1 metric M - lambda L_d factors 26K unknowns 3x slower than SimplicialLDLT, 78K about as fast,
/// 164K 4x faster (0.64 s against 2.7 s) and 3 x 164K (the isometric priors' 3 x 3 blocks) 25x
/// faster (4.0 s against 108 s).
class Sparse_cholesky {
public:
  using Scalar = double;
  using RealScalar = double;
  using StorageIndex = Sparse_matrix::StorageIndex;
  using MatrixType = Sparse_matrix;
  static constexpr Eigen::Index supernodal_from = 100000;

  Sparse_cholesky() = default;
  explicit Sparse_cholesky(const Sparse_matrix& A) { compute(A); }

  void analyzePattern(const Sparse_matrix& A) {
    remember_pattern(A);
#ifdef CGAL_LINKED_WITH_CHOLMOD
    if (A.rows() >= supernodal_from) {
      supernodal_ = std::make_unique<Supernodal>();
      supernodal_->analyzePattern(A);
      return;
    }
    supernodal_.reset();
#endif
    simplicial_.analyzePattern(A);
  }
  void factorize(const Sparse_matrix& A) {
#ifdef CGAL_LINKED_WITH_CHOLMOD
    if (supernodal_) {
      supernodal_->factorize(A);
      return;
    }
#endif
    simplicial_.factorize(A);
  }
  void compute(const Sparse_matrix& A) {
    if (!same_pattern(A)) analyzePattern(A);
    factorize(A);
  }
  Eigen::ComputationInfo info() const {
#ifdef CGAL_LINKED_WITH_CHOLMOD
    if (supernodal_) return supernodal_->info();
#endif
    return simplicial_.info();
  }
  Eigen::Index rows() const { return rows_; }
  Eigen::Index cols() const { return rows_; }

  template <class Rhs>
  Eigen::Matrix<double, Eigen::Dynamic, Rhs::ColsAtCompileTime> solve(const Eigen::MatrixBase<Rhs>& b) const {
#ifdef CGAL_LINKED_WITH_CHOLMOD
    if (supernodal_) return supernodal_->solve(b);
#endif
    return simplicial_.solve(b);
  }

private:
#ifdef CGAL_LINKED_WITH_CHOLMOD
  using Supernodal = Eigen::CholmodSupernodalLLT<Sparse_matrix>;
  std::unique_ptr<Supernodal> supernodal_;  // Eigen's CHOLMOD wrappers are neither copied nor moved
#endif
  Eigen::SimplicialLDLT<Sparse_matrix> simplicial_;
  Eigen::Index rows_ = -1;
  std::vector<StorageIndex> outer_, inner_;

  void remember_pattern(const Sparse_matrix& A) {
    rows_ = A.rows();
    if (!A.isCompressed()) {
      outer_.clear();
      inner_.clear();
      return;
    }
    outer_.assign(A.outerIndexPtr(), A.outerIndexPtr() + A.outerSize() + 1);
    inner_.assign(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros());
  }
  bool same_pattern(const Sparse_matrix& A) const {
    return A.isCompressed() && A.rows() == rows_ && !outer_.empty() && A.nonZeros() == Eigen::Index(inner_.size()) &&
           std::equal(outer_.begin(), outer_.end(), A.outerIndexPtr()) &&
           std::equal(inner_.begin(), inner_.end(), A.innerIndexPtr());
  }
};

}  // namespace internal
}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
