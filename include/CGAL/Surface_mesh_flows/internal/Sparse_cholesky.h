// SPDX-License-Identifier: LGPL-3.0-or-later
// The sparse Cholesky factorization of the package's symmetric positive-definite systems:
// Eigen's SimplicialLDLT, with the fill-reducing ordering that predicts fewer flops of Eigen's
// AMD and, when the library is linked with CHOLMOD (CGAL_LINKED_WITH_CHOLMOD), CHOLMOD's choice
// (AMD or METIS nested dissection); the symbolic analysis reused while the pattern stays.
#ifndef CGAL_SURFACE_MESH_FLOWS_INTERNAL_SPARSE_CHOLESKY_H
#define CGAL_SURFACE_MESH_FLOWS_INTERNAL_SPARSE_CHOLESKY_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>
#include <CGAL/Surface_mesh_flows/internal/parallel_for.h>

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

/// SimplicialLDLT with the flops its analysis predicts (sum of the squared column counts of L).
template <class Ordering>
class Counted_ldlt : public Eigen::SimplicialLDLT<Sparse_matrix, Eigen::Lower, Ordering> {
public:
  double predicted_flops() const {
    double flops = 0;
    for (Eigen::Index j = 0; j < this->m_nonZerosPerCol.size(); ++j)
      flops += double(this->m_nonZerosPerCol[j]) * double(this->m_nonZerosPerCol[j]);
    return flops;
  }
};

#ifdef CGAL_LINKED_WITH_CHOLMOD
/// An Eigen ordering functor: the fill-reducing permutation CHOLMOD's analysis chooses.
struct Cholmod_ordering {
  template <class MatrixType>
  void operator()(const MatrixType& A, Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>& permutation) {
    struct Analysis : Eigen::CholmodSimplicialLDLT<Sparse_matrix> {
      const cholmod_factor* factor() const { return m_cholmodFactor; }
    } analysis;
    analysis.analyzePattern(A);
    permutation.resize(int(A.rows()));
    const cholmod_factor* L = analysis.factor();
    if (analysis.info() != Eigen::Success || !L || !L->Perm) {  // no ordering: the natural one
      permutation.setIdentity();
      return;
    }
    const int* order = static_cast<const int*>(L->Perm);
    std::copy(order, order + A.rows(), permutation.indices().data());
  }
};
#endif

/// An Eigen-style SPD solver (`analyzePattern`, `factorize`, `compute`, `info`, `solve`):
/// SimplicialLDLT, whose `compute` analyzes the pattern only when it differs from the last one
/// (the flows refactor the same mesh's matrices many times). From `compare_orderings_from`
/// unknowns, with CHOLMOD, the analysis is done with both orderings and the one predicting fewer
/// flops is kept: on the regular icosahedral meshes of cortical surfaces METIS's nested
/// dissection has 2.5x fewer (fsaverage's 164K H1 metric refactors in 1.1 s instead of 3.1 s);
/// on irregular meshes AMD is as good or slightly better (5-10% fewer flops) and stays.
class Sparse_cholesky {
public:
  using Scalar = double;
  using RealScalar = double;
  using StorageIndex = Sparse_matrix::StorageIndex;
  using MatrixType = Sparse_matrix;
  static constexpr Eigen::Index compare_orderings_from = 50000;
  static constexpr Eigen::Index concurrent_columns_from = 4000;

  Sparse_cholesky() = default;
  explicit Sparse_cholesky(const Sparse_matrix& A) { compute(A); }

  void analyzePattern(const Sparse_matrix& A) {
    remember_pattern(A);
    amd_.analyzePattern(A);
#ifdef CGAL_LINKED_WITH_CHOLMOD
    nested_.reset();
    if (A.rows() >= compare_orderings_from && amd_.info() == Eigen::Success) {
      auto nested = std::make_unique<Counted_ldlt<Cholmod_ordering>>();
      nested->analyzePattern(A);
      if (nested->info() == Eigen::Success && nested->predicted_flops() < amd_.predicted_flops()) nested_ = std::move(nested);
    }
#endif
  }
  void factorize(const Sparse_matrix& A) {
#ifdef CGAL_LINKED_WITH_CHOLMOD
    if (nested_) {
      nested_->factorize(A);
      return;
    }
#endif
    amd_.factorize(A);
  }
  void compute(const Sparse_matrix& A) {
    if (!same_pattern(A)) analyzePattern(A);
    factorize(A);
  }
  Eigen::ComputationInfo info() const {
#ifdef CGAL_LINKED_WITH_CHOLMOD
    if (nested_) return nested_->info();
#endif
    return amd_.info();
  }
  /// Whether the analysis kept CHOLMOD's ordering (false without CHOLMOD).
  bool uses_cholmod_ordering() const {
#ifdef CGAL_LINKED_WITH_CHOLMOD
    return bool(nested_);
#else
    return false;
#endif
  }
  /// The flops the kept analysis predicts for a factorization.
  double predicted_flops() const {
#ifdef CGAL_LINKED_WITH_CHOLMOD
    if (nested_) return nested_->predicted_flops();
#endif
    return amd_.predicted_flops();
  }
  Eigen::Index rows() const { return rows_; }
  Eigen::Index cols() const { return rows_; }

  /// The columns of `b` are solved concurrently (with TBB) from `concurrent_columns_from` rows,
  /// with the results of a sequential solve, bit for bit. Measured: the volume-controlled
  /// fairing step of a 40K-vertex cortical surface, whose GMRES products are three-column
  /// solves, 21% faster; the three-column solve alone (bench_sparse_cholesky) 0-15%. Smaller
  /// systems solve in a fraction of a millisecond (0.17 ms at 2775 rows), where tasks would
  /// cost about as much as they save.
  template <class Rhs>
  Eigen::Matrix<double, Eigen::Dynamic, Rhs::ColsAtCompileTime> solve(const Eigen::MatrixBase<Rhs>& b) const {
    if (b.cols() == 1 || b.rows() < concurrent_columns_from) return solve_sequentially(b);
    Eigen::Matrix<double, Eigen::Dynamic, Rhs::ColsAtCompileTime> x(b.rows(), b.cols());
    parallel_for(std::size_t(b.cols()), [&](std::size_t c) {
      x.col(Eigen::Index(c)) = solve_sequentially(b.col(Eigen::Index(c)));
    });
    return x;
  }

private:
  template <class Rhs>
  Eigen::Matrix<double, Eigen::Dynamic, Rhs::ColsAtCompileTime> solve_sequentially(const Eigen::MatrixBase<Rhs>& b) const {
#ifdef CGAL_LINKED_WITH_CHOLMOD
    if (nested_) return nested_->solve(b);
#endif
    return amd_.solve(b);
  }

  Counted_ldlt<Eigen::AMDOrdering<StorageIndex>> amd_;
#ifdef CGAL_LINKED_WITH_CHOLMOD
  std::unique_ptr<Counted_ldlt<Cholmod_ordering>> nested_;  // Eigen's solvers are neither copied nor moved
#endif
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
