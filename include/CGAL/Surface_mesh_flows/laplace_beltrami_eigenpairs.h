// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_LAPLACE_BELTRAMI_EIGENPAIRS_H
#define CGAL_SURFACE_MESH_FLOWS_LAPLACE_BELTRAMI_EIGENPAIRS_H

#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>

#include <Eigen/SparseCholesky>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>

#include <algorithm>
#include <numeric>
#include <string>
#include <vector>

namespace CGAL {
namespace Surface_mesh_flows {

/// Settings of `laplace_beltrami_eigenpairs()`; every field has a working default.
struct Eigenpairs_options {
  /// The shift sigma of the shift-invert iteration, relative to 1 / area (the scale of the
  /// eigenvalues: lambda_k ~ 4 pi k / area by Weyl's law). Negative, so that L - sigma M is
  /// positive definite and factored by a sparse Cholesky (LDLT) decomposition.
  double relative_shift = -1e-3;
  /// Restarts of the implicitly restarted Lanczos iteration at most; beyond: `Invalid_input`
  /// is not thrown, `Eigenpairs::converged` is false (never a hang).
  int max_iterations = 1000;
  double tolerance = 1e-10;  ///< relative tolerance of the Ritz values (Spectra's `tol`)
  /// Components with fewer vertices than this share of the mesh are called "tiny" in the
  /// message of the connectivity check (which refuses any mesh of more than one component).
  double tiny_component_share = 0.01;
};

/// The eigenpairs found, smallest eigenvalue first.
struct Eigenpairs {
  Vector values;            ///< lambda_1 <= ... <= lambda_k (k), lambda_1 ~ 0
  Eigen::MatrixXd vectors;  ///< Phi (P x k), M-orthonormal: Phi^T M Phi = I
  int iterations = 0;       ///< Lanczos restarts used
  bool converged = false;   ///< all k pairs converged within `max_iterations`
};

namespace internal {

// y = (L - sigma M)^-1 x for Spectra's shift-invert mode. Written here because Spectra's own
// SymShiftInvert factors the sparse matrix by LU; L - sigma M is SPD for sigma < 0, and a
// Cholesky (LDLT) factorization takes half the work and memory.
class Sparse_shift_invert_ldlt {
public:
  using Scalar = double;
  Sparse_shift_invert_ldlt(const Sparse_matrix& A, const Sparse_matrix& B) : A_(A), B_(B) {}
  Eigen::Index rows() const { return A_.rows(); }
  Eigen::Index cols() const { return A_.cols(); }
  void set_shift(double sigma) {
    ldlt_.compute(A_ - sigma * B_);
    if (ldlt_.info() != Eigen::Success)
      throw Invalid_input("Laplace-Beltrami eigenpairs: L - sigma M cannot be factored (degenerate mesh?)");
  }
  void perform_op(const double* x, double* y) const {
    Eigen::Map<Vector>(y, rows()) = ldlt_.solve(Eigen::Map<const Vector>(x, rows()));
  }

private:
  const Sparse_matrix& A_;
  const Sparse_matrix& B_;
  Eigen::SimplicialLDLT<Sparse_matrix> ldlt_;
};

// Connected components of the vertex graph: a component label per vertex, and the count.
inline int vertex_components(const Discrete_geometry& g, std::vector<int>& label) {
  const std::size_t n = std::size_t(g.number_of_vertices());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[std::size_t(v)] != v) v = parent[std::size_t(v)] = parent[std::size_t(parent[std::size_t(v)])];
    return v;
  };
  for (const auto& [i, j] : g.edges()) parent[std::size_t(find(i))] = find(j);
  label.assign(n, -1);
  std::vector<int> id(n, -1);
  int count = 0;
  for (std::size_t v = 0; v < n; ++v) {
    const int r = find(int(v));
    if (id[std::size_t(r)] < 0) id[std::size_t(r)] = count++;
    label[v] = id[std::size_t(r)];
  }
  return count;
}

}  // namespace internal

/// The `k` smallest eigenpairs of the Laplace-Beltrami operator of a connected triangle mesh,
/// as the generalized symmetric problem (SPEC 8)
///   L phi = lambda M phi,   L = -L_d (positive semi-definite cotangent Laplacian, P x P),
///                           M = the lumped mass of `g` (diagonal, positive),
/// with Phi^T M Phi = I (so Phi^+ = Phi^T M) and lambda_1 = 0 (constant phi_1, up to rounding).
/// Computed by Spectra's implicitly restarted Lanczos method in shift-invert mode
/// (`SymGEigsShiftSolver`) with the shift `relative_shift / area`, which keeps L - sigma M
/// definite; the eigenvalues are those of the mesh as given (they scale as 1 / area).
/// Cost: one sparse Cholesky factorization, then per restart about 2k solves and O(P k^2)
/// (k + max(10, k / 5) pairs are iterated, the first k returned).
/// \throws Invalid_input when k < 1 or k >= P, or when the mesh has several connected
///         components (the null space of L then has one dimension per component, and a basis
///         of it mixes them: the message gives their count and the smallest one's size).
/// Non-convergence within `max_iterations` is reported by `Eigenpairs::converged` = false
/// with the pairs that converged (possibly none).
inline Eigenpairs laplace_beltrami_eigenpairs(const Discrete_geometry& g, int k,
                                              const Eigenpairs_options& options = Eigenpairs_options()) {
  const Eigen::Index P = g.number_of_vertices();
  if (k < 1 || Eigen::Index(k) >= P)
    throw Invalid_input("Laplace-Beltrami eigenpairs: asked for " + std::to_string(k) +
                        " eigenpairs of a mesh of " + std::to_string(P) + " vertices (need 1 <= k < P)");
  if (!(options.relative_shift < 0) || options.max_iterations < 1 || !(options.tolerance > 0))
    throw Invalid_input("Laplace-Beltrami eigenpairs: the shift must be negative, the iterations "
                        "and the tolerance positive");
  std::vector<int> label;
  if (const int components = internal::vertex_components(g, label); components > 1) {
    std::vector<int> size(std::size_t(components), 0);
    for (int l : label) ++size[std::size_t(l)];
    const int smallest = *std::min_element(size.begin(), size.end());
    const bool tiny = double(smallest) < options.tiny_component_share * double(P);
    throw Invalid_input("Laplace-Beltrami eigenpairs: the mesh has " + std::to_string(components) +
                        " connected components (the smallest has " + std::to_string(smallest) +
                        " vertices" + (tiny ? ", a tiny one: remove it" : "") +
                        "); a spectral basis needs one connected surface");
  }
  const Sparse_matrix L = -g.cotangent_laplacian();
  Sparse_matrix M(P, P);
  {
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(std::size_t(P));
    for (Eigen::Index i = 0; i < P; ++i) t.emplace_back(i, i, g.mass()(i));
    M.setFromTriplets(t.begin(), t.end());
  }
  const double sigma = options.relative_shift / g.area();
  internal::Sparse_shift_invert_ldlt op(L, M);
  Spectra::SparseSymMatProd<double> bop(M);
  // A few pairs beyond k: Lanczos can miss one copy of a multiple eigenvalue at the edge of the
  // wanted set (on a sphere, k = 10 returned four of the five l = 2 pairs and an l = 3 one).
  const Eigen::Index nev = k + std::min<Eigen::Index>(P - 1 - k, std::max(10, k / 5));
  const Eigen::Index ncv = std::min<Eigen::Index>(P, std::max<Eigen::Index>(2 * nev + 1, 20));
  Spectra::SymGEigsShiftSolver<internal::Sparse_shift_invert_ldlt, Spectra::SparseSymMatProd<double>,
                               Spectra::GEigsMode::ShiftInvert>
      solver(op, bop, nev, ncv, sigma);
  solver.init();
  solver.compute(Spectra::SortRule::LargestMagn, options.max_iterations, options.tolerance,
                 Spectra::SortRule::SmallestAlge);
  Eigenpairs out;
  out.iterations = int(solver.num_iterations());
  out.converged = solver.info() == Spectra::CompInfo::Successful;
  if (!out.converged) return out;
  out.values = solver.eigenvalues().head(k);
  out.vectors = solver.eigenvectors().leftCols(k);
  // Spectra returns B-normalized vectors; sort ascending (SmallestAlge already does) and fix
  // the sign so that each vector's largest-magnitude entry is positive (a reproducible basis).
  for (Eigen::Index j = 0; j < out.vectors.cols(); ++j) {
    Eigen::Index imax;
    out.vectors.col(j).cwiseAbs().maxCoeff(&imax);
    if (out.vectors(imax, j) < 0) out.vectors.col(j) *= -1;
  }
  return out;
}

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
