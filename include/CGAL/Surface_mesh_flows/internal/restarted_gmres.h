// SPDX-License-Identifier: LGPL-3.0-or-later
// Restarted GMRES(m) (Saad and Schultz 1986) for a matrix-free operator: each cycle minimizes
// |b - S x| over x0 + span{r0, S r0, ..., S^(m-1) r0} (Arnoldi with modified Gram-Schmidt, Givens
// rotations on the Hessenberg matrix). Written here because Eigen's GMRES (unsupported module)
// needs a sparse-matrix-like wrapper type around a matrix-free operator.
#ifndef CGAL_SURFACE_MESH_FLOWS_INTERNAL_RESTARTED_GMRES_H
#define CGAL_SURFACE_MESH_FLOWS_INTERNAL_RESTARTED_GMRES_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace CGAL {
namespace Surface_mesh_flows {
namespace internal {

/// Solves S x = b from the guess in x, until |b - S x| <= tolerance |b| or `max_products`
/// products S v. `S(v)` returns the product as a `Vector`. Returns the relative residual
/// |b - S x| / |b| reached (infinity when x is not finite); `products` (if given) receives the
/// number of products used.
template <class Operator>
double restarted_gmres(const Operator& S, const Vector& b, Vector& x, double tolerance, int max_products,
                     int restart = 40, int* products = nullptr) {
  const double b_norm = b.norm(), stop = tolerance * b_norm;
  int used = 0;
  double residual = 0;
  if (x.size() != b.size()) x = Vector::Zero(b.size());
  while (true) {
    const Vector r = b - S(x);
    const double beta = r.norm();
    residual = b_norm > 0 ? beta / b_norm : beta;
    if (beta <= stop || !std::isfinite(beta) || used >= max_products) break;
    const int m = std::min(restart, max_products - used);
    Eigen::MatrixXd V(b.size(), m + 1);
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m + 1, m);
    Vector cosines(m), sines(m), g = Vector::Zero(m + 1);
    g(0) = beta;
    V.col(0) = r / beta;
    int k = 0;
    while (k < m) {
      Vector w = S(V.col(k));
      ++used;
      for (int j = 0; j <= k; ++j) {
        H(j, k) = V.col(j).dot(w);
        w -= H(j, k) * V.col(j);
      }
      H(k + 1, k) = w.norm();
      if (H(k + 1, k) > 0) V.col(k + 1) = w / H(k + 1, k);  // 0: the space is invariant, x is exact
      for (int j = 0; j < k; ++j) {
        const double a = H(j, k), c = H(j + 1, k);
        H(j, k) = cosines(j) * a + sines(j) * c;
        H(j + 1, k) = -sines(j) * a + cosines(j) * c;
      }
      const double d = std::hypot(H(k, k), H(k + 1, k));
      if (!(d > 0)) break;  // S singular on the Krylov space
      cosines(k) = H(k, k) / d;
      sines(k) = H(k + 1, k) / d;
      H(k, k) = d;
      H(k + 1, k) = 0;
      g(k + 1) = -sines(k) * g(k);
      g(k) *= cosines(k);
      ++k;
      if (std::abs(g(k)) <= stop) break;
    }
    if (k == 0) break;
    x += V.leftCols(k) * H.topLeftCorner(k, k).triangularView<Eigen::Upper>().solve(g.head(k));
  }
  if (products) *products = used;
  return x.allFinite() ? residual : std::numeric_limits<double>::infinity();
}

}  // namespace internal
}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
