// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_COTANGENT_LAPLACIAN_H
#define CGAL_SURFACE_MESH_FLOWS_COTANGENT_LAPLACIAN_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>
#include <CGAL/Surface_mesh_flows/internal/face_cotangents.h>

#include <algorithm>
#include <utility>
#include <vector>

namespace CGAL {
namespace Surface_mesh_flows {

/// The integrated cotangent Laplacian L_d, P x P sparse:
///   (L_d)_ij = (cot a_ij + cot b_ij) / 2 for an edge ij (a, b the angles opposite to it; one
///   term on a boundary edge), (L_d)_ii = -sum_j (L_d)_ij.
/// Sign convention (as libigl and pmp): symmetric, rows sum to 0, negative semi-definite, so
/// that -X^T L_d X is twice the Dirichlet energy and -L_d X is the area gradient dA/dX.
/// Cost O(P + F).  Pinkall and Polthier 1993; Meyer et al. 2003.
inline Sparse_matrix cotangent_laplacian(const Vertex_matrix& V, const Face_matrix& F) {
  const Vertex_matrix C = internal::face_cotangents(V, F);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(F.rows()) * 12);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int i = F(f, (c + 1) % 3), j = F(f, (c + 2) % 3);
      const double w = 0.5 * C(f, c);
      triplets.emplace_back(i, j, w);
      triplets.emplace_back(j, i, w);
      triplets.emplace_back(i, i, -w);
      triplets.emplace_back(j, j, -w);
    }
  Sparse_matrix L(V.rows(), V.rows());
  L.setFromTriplets(triplets.begin(), triplets.end());
  return L;
}

namespace internal {

/// Where each face corner's weight goes in the compressed storage of L_d, so that L_d of new
/// positions on the same faces is refilled in one pass, without the triplets, their sort and a
/// new allocation (on a 164K-vertex surface that assembly took about a tenth of a flow step).
/// The sums run in the order of `cotangent_laplacian()`'s, so the values are the same bit for bit.
class Cotangent_laplacian_slots {
public:
  /// \param L `cotangent_laplacian(V, F)` for some positions V on the faces F
  Cotangent_laplacian_slots(const Sparse_matrix& L, const Face_matrix& F) : slots_(std::size_t(F.rows()) * 12) {
    auto slot = [&L](int row, int col) {
      const int* begin = L.innerIndexPtr() + L.outerIndexPtr()[col];
      const int* end = L.innerIndexPtr() + L.outerIndexPtr()[col + 1];
      return int(std::lower_bound(begin, end, row) - L.innerIndexPtr());
    };
    std::size_t k = 0;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int c = 0; c < 3; ++c) {
        const int i = F(f, (c + 1) % 3), j = F(f, (c + 2) % 3);
        for (const auto& [row, col] : {std::pair{i, j}, std::pair{j, i}, std::pair{i, i}, std::pair{j, j}})
          slots_[k++] = slot(row, col);
      }
  }

  /// L = cotangent_laplacian(V, F), L having the pattern the slots were made for.
  void fill(const Vertex_matrix& V, const Face_matrix& F, Sparse_matrix& L) const {
    const Vertex_matrix C = face_cotangents(V, F);
    double* values = L.valuePtr();
    std::fill(values, values + L.nonZeros(), 0.0);
    std::size_t k = 0;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int c = 0; c < 3; ++c) {
        const double w = 0.5 * C(f, c);
        values[slots_[k++]] += w;
        values[slots_[k++]] += w;
        values[slots_[k++]] -= w;
        values[slots_[k++]] -= w;
      }
  }

private:
  std::vector<int> slots_;  // per face corner: (i, j), (j, i), (i, i), (j, j), i and j the edge opposite
};

}  // namespace internal

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
