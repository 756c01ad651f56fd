// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_MATCHING_SPECTRAL_START_H
#define CGAL_SURFACE_MESH_MATCHING_SPECTRAL_START_H

#include <CGAL/Surface_mesh_flows/laplace_beltrami_eigenpairs.h>
#include <CGAL/Surface_mesh_matching/internal/Functional_maps.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Surface_mesh_matching {

/// Settings of `spectral_start()`; every field has a working default. Both meshes are scaled
/// to unit area first, so the settings do not depend on the meshes' size.
struct Spectral_start_options {
  /// k of the least-squares fit (C is k x k, its normal equations k^2 x k^2); also the WKS
  /// basis. 30: on a 642-vertex shape and its shuffled copy 50 recovered the same map (exactly)
  /// in 2.8 s of fit against 0.25 s; ZoomOut only keeps the top-left k0 x k0 block.
  int fit_size = 30;
  int zoomout_start = 20;  ///< k0: ZoomOut starts from the top-left k0 x k0 block of the fit
  /// s: the basis grows by s per ZoomOut round. 10: on armadillo, camel and man pose pairs
  /// (2000-3400 vertices) the maps of steps 5 and 10 were within 0.01% RMS, in half the time.
  int zoomout_step = 10;
  int zoomout_end = 150;   ///< k_max: the last ZoomOut size (capped at a fifth of the smaller mesh)
  int wks_energies = 100;  ///< number of wave kernel signature energies (descriptors)
  double wks_sigma = 7;    ///< WKS sigma in units of the energy spacing
  /// Descriptors used by the commutativity and orientation terms (evenly chosen among the WKS
  /// energies; each adds two dense k^2 x k^2 Kronecker terms to the fit).
  int commutativity_descriptors = 8;
  double w_descriptor = 1;  ///< weight of |C A - B|^2
  double w_lap = 1e-2;      ///< weight of the Laplacian commutativity (normalized, see fit)
  double w_dc = 1e-1;       ///< weight of the descriptor (multiplication) commutativity
  double w_or = 1e-1;       ///< weight of the orientation term (0: mirror maps cost nothing)
  double w_landmark = 10;   ///< weight of the landmark (delta function) descriptors
  double ridge = 1e-8;      ///< Tikhonov term keeping the fit's normal equations definite
  Surface_mesh_flows::Eigenpairs_options eigenpairs;  ///< of the Laplace-Beltrami bases
};

/// What `spectral_start()` found.
struct Spectral_start {
  std::vector<int> target_vertex;  ///< S(x): the target vertex of each template vertex
  Eigen::MatrixXd C;               ///< the last functional map (k_end x k_end, target to template)
  Eigen::MatrixXd fitted_C;        ///< the least-squares fit (fit_size x fit_size), before ZoomOut
  int basis_size = 0;              ///< k_end actually used
  double eigenpairs_seconds = 0, fit_seconds = 0, zoomout_seconds = 0;
  double seconds() const { return eigenpairs_seconds + fit_seconds + zoomout_seconds; }
};

namespace internal {
inline void check_spectral_start_options(const Spectral_start_options& o) {
  if (o.fit_size < 3 || o.zoomout_start < 2 || o.zoomout_step < 1 || o.zoomout_end < o.zoomout_start ||
      o.wks_energies < 1 || o.commutativity_descriptors < 0 || !(o.wks_sigma > 0) || o.w_descriptor < 0 ||
      o.w_lap < 0 || o.w_dc < 0 || o.w_or < 0 || o.w_landmark < 0 || o.ridge < 0)
    throw SMF::Invalid_input("spectral start: inconsistent options (need fit_size >= 3, 2 <= zoomout_start "
                             "<= zoomout_end, positive step, energies and sigma, non-negative weights)");
}
}  // namespace internal

/// A global, label-free correspondence between two near-isometric surfaces (SPEC 8): a
/// functional map (Ovsjanikov et al. 2012) fitted to wave kernel signatures with Laplacian,
/// descriptor and orientation commutativity (Ren et al. 2018), refined by ZoomOut (Melzi et
/// al. 2019), then read out as a pointwise map. With Phi_X, Phi_Y the M-orthonormal
/// Laplace-Beltrami bases (`laplace_beltrami_eigenpairs()`), Phi^+ = Phi^T M:
///   min_C |C A - B|^2 + w_lap |C Lambda_Y - Lambda_X C|^2 + w_dc sum_i |C P_i - Q_i C|^2
///         + w_or sum_i |C O_Y,i - O_X,i C|^2,
/// A = Phi_Y^+ D_Y, B = Phi_X^+ D_X (WKS and landmark deltas), P_i, Q_i the reduced
/// multiplication operators of descriptor i, O_i those of f -> <n x grad d_i, grad f>;
/// then ZoomOut from k0: S(x) = argmin_y |Phi_Y(y, :k) C^T - Phi_X(x, :k)|, C = Phi_X,k+s^+ Pi_S
/// Phi_Y,k+s, until k_end. (C applied to the target's rows, as in ZoomOut, not to the
/// template's: the fitted C shrinks functions, and Phi_X C pulled the queries towards the
/// rows of small norm; on armadillo pose pairs that doubled the pointwise error.)
/// \param tmpl, target connected, consistently oriented triangle meshes (n_X, n_Y vertices)
/// \param landmarks (template vertex, target vertex) pairs: delta-function descriptors in the
///        fit, and fixed in every pointwise map
/// Cost: two eigen-decompositions of k_end pairs, the fit O(fit_size^6 / 3) (0.25 s at 30, 2.8 s at 50),
/// ZoomOut O(n_X n_Y k) per round (brute-force nearest rows): meant for a few thousand
/// vertices, e.g. the coarsest level of a matching hierarchy.
/// \throws Invalid_input on meshes of several components, too few vertices, inconsistent
///         settings, landmarks out of range, or eigenpairs that do not converge.
inline Spectral_start spectral_start(const Surface_mesh_flows::Discrete_geometry& tmpl,
                                     const Surface_mesh_flows::Discrete_geometry& target,
                                     const Spectral_start_options& options = Spectral_start_options(),
                                     const std::vector<std::pair<int, int>>& landmarks = {}) {
  namespace SMF = Surface_mesh_flows;
  using clock = std::chrono::steady_clock;
  auto seconds_since = [](clock::time_point t) { return std::chrono::duration<double>(clock::now() - t).count(); };
  const Spectral_start_options& o = options;
  internal::check_spectral_start_options(o);
  for (const auto& [x, y] : landmarks)
    if (x < 0 || x >= tmpl.number_of_vertices() || y < 0 || y >= target.number_of_vertices())
      throw SMF::Invalid_input("spectral start: landmark (" + std::to_string(x) + ", " + std::to_string(y) +
                               ") is out of range");
  const Eigen::Index n_min = std::min(tmpl.number_of_vertices(), target.number_of_vertices());
  const int k_end = int(std::min<Eigen::Index>(o.zoomout_end, n_min / 5));
  const int k_fit = std::min(o.fit_size, k_end), k0 = std::min(o.zoomout_start, k_fit);
  if (k_fit < 3)
    throw SMF::Invalid_input("spectral start: the meshes are too small for a spectral basis (" +
                             std::to_string(n_min) + " vertices)");
  Spectral_start out;
  auto start = clock::now();
  // unit-area copies: eigenvalues, descriptors and weights become scale-free
  auto unit = [](const SMF::Discrete_geometry& g) {
    return SMF::Discrete_geometry(g.positions() / std::sqrt(g.area()), g.faces());
  };
  const SMF::Discrete_geometry X = unit(tmpl), Y = unit(target);
  SMF::Eigenpairs ex, ey;
  auto eigen = [&](const SMF::Discrete_geometry& g, SMF::Eigenpairs& e, const char* which) {
    try {
      e = SMF::laplace_beltrami_eigenpairs(g, k_end, o.eigenpairs);
    } catch (const SMF::Invalid_input& error) {
      throw SMF::Invalid_input(std::string("spectral start: the ") + which + ": " + error.what());
    }
    if (!e.converged)
      throw SMF::Invalid_input(std::string("spectral start: the ") + which + "'s eigenpairs did not converge in " +
                               std::to_string(o.eigenpairs.max_iterations) + " iterations");
  };
  X.mass(), Y.mass(), X.cotangent_laplacian(), Y.cotangent_laplacian();  // cached before the concurrent reads
  internal::parallel_invoke([&] { eigen(X, ex, "template"); }, [&] { eigen(Y, ey, "target"); });
  out.eigenpairs_seconds = seconds_since(start);

  start = clock::now();
  const Eigen::MatrixXd PX = ex.vectors.leftCols(k_fit), PY = ey.vectors.leftCols(k_fit);
  const Eigen::MatrixXd DX = internal::wave_kernel_signatures(ex.values.head(k_fit), PX, X.mass(), o.wks_energies, o.wks_sigma);
  const Eigen::MatrixXd DY = internal::wave_kernel_signatures(ey.values.head(k_fit), PY, Y.mass(), o.wks_energies, o.wks_sigma);
  // Every term is a mean over its descriptors, and each operator pair is scaled to a mean
  // Frobenius norm of 1: unscaled, the orientation operators (gradients of the descriptors
  // against those of the basis) outweighed the descriptor term by orders of magnitude, and on
  // an armadillo pose pair the fit shrank C to fit them (27% correspondence RMS).
  const Eigen::Index q = DX.cols() + Eigen::Index(landmarks.size());
  Eigen::MatrixXd A(k_fit, q), B(k_fit, q);
  const double wd = std::sqrt(o.w_descriptor / double(DX.cols()));
  A.leftCols(DX.cols()) = wd * PY.transpose() * Y.mass().asDiagonal() * DY;
  B.leftCols(DX.cols()) = wd * PX.transpose() * X.mass().asDiagonal() * DX;
  for (std::size_t l = 0; l < landmarks.size(); ++l) {  // delta functions: Phi^+ (e_v / M_vv) = Phi(v, :)
    const Eigen::Index c = DX.cols() + Eigen::Index(l);
    A.col(c) = std::sqrt(o.w_landmark) * PY.row(landmarks[l].second).transpose().normalized();
    B.col(c) = std::sqrt(o.w_landmark) * PX.row(landmarks[l].first).transpose().normalized();
  }
  std::vector<internal::Commutativity_term> terms;
  if (o.commutativity_descriptors > 0 && (o.w_dc > 0 || o.w_or > 0)) {
    const internal::Face_gradients gx = internal::face_gradients(X), gy = internal::face_gradients(Y);
    const Eigen::MatrixXd mx = internal::face_means(X.faces(), PX), my = internal::face_means(Y.faces(), PY);
    const int n = std::min<int>(o.commutativity_descriptors, int(DX.cols()));
    for (int i = 0; i < n; ++i) {
      const Eigen::Index t = n == 1 ? DX.cols() / 2 : Eigen::Index(std::lround(double(i) * double(DX.cols() - 1) / (n - 1)));
      auto add = [&](Eigen::MatrixXd P, Eigen::MatrixXd Q, double w) {
        const double scale = 2 / std::max(P.norm() + Q.norm(), 1e-300);
        terms.push_back({scale * P, scale * Q, w / n});
      };
      if (o.w_dc > 0)
        add(internal::multiplication_operator(PY, Y.mass(), DY.col(t)),
            internal::multiplication_operator(PX, X.mass(), DX.col(t)), o.w_dc);
      if (o.w_or > 0)
        add(internal::orientation_operator(Y, gy, PY, my, DY.col(t)),
            internal::orientation_operator(X, gx, PX, mx, DX.col(t)), o.w_or);
    }
  }
  out.fitted_C = internal::fit_functional_map(A, B, ex.values.head(k_fit), ey.values.head(k_fit), o.w_lap, terms, o.ridge);
  out.fit_seconds = seconds_since(start);

  start = clock::now();
  Eigen::MatrixXd C = out.fitted_C.topLeftCorner(k0, k0);
  auto pointwise = [&](const Eigen::MatrixXd& c) {
    const Eigen::Index k = c.rows();
    std::vector<int> S = internal::pointwise_map(ex.vectors.leftCols(k), ey.vectors.leftCols(k) * c.transpose());
    for (const auto& [x, y] : landmarks) S[std::size_t(x)] = y;
    return S;
  };
  for (int k = k0; k < k_end;) {
    const std::vector<int> S = pointwise(C);
    k = std::min(k + o.zoomout_step, k_end);
    C = internal::functional_map_of(S, ex.vectors, X.mass(), ey.vectors, k);
  }
  out.target_vertex = pointwise(C);
  out.C = std::move(C);
  out.basis_size = int(out.C.rows());
  out.zoomout_seconds = seconds_since(start);
  return out;
}

}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
