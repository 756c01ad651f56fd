// SPDX-License-Identifier: LGPL-3.0-or-later
// The pieces of the spectral start (SPEC 8): wave kernel signatures, reduced multiplication and
// orientation operators, the functional-map least-squares fit, the pointwise map from a
// functional map, and the functional map of a pointwise map.
#ifndef CGAL_SURFACE_MESH_MATCHING_INTERNAL_FUNCTIONAL_MAPS_H
#define CGAL_SURFACE_MESH_MATCHING_INTERNAL_FUNCTIONAL_MAPS_H

#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>
#include <CGAL/Surface_mesh_matching/internal/parallel_for.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <vector>

namespace CGAL {
namespace Surface_mesh_matching {
namespace internal {

namespace SMF = Surface_mesh_flows;

/// Wave kernel signatures (Aubry et al. 2011), P x n_e:
///   WKS(x, e) = sum_j phi_j(x)^2 g_j(e) / sum_j g_j(e),  g_j(e) = exp(-(e - log lambda_j)^2 / (2 s^2)),
/// j = 2..k (lambda_1 = 0 has no logarithm), e spread evenly over [log lambda_2, log lambda_k],
/// s = sigma_factor times their spacing. Each column is then scaled to unit M-norm.
inline Eigen::MatrixXd wave_kernel_signatures(const Eigen::VectorXd& values, const Eigen::MatrixXd& Phi,
                                              const SMF::Vector& mass, int energies, double sigma_factor) {
  const Eigen::Index k = values.size();
  const double e_min = std::log(std::max(values(1), 1e-12)), e_max = std::log(std::max(values(k - 1), 1e-12));
  const double spacing = (e_max - e_min) / double(std::max(1, energies - 1));
  const double s = sigma_factor * spacing;
  Eigen::MatrixXd G(k - 1, energies);  // g_j(e_t), normalized over j
  for (int t = 0; t < energies; ++t) {
    const double e = e_min + spacing * t;
    double sum = 0;
    for (Eigen::Index j = 1; j < k; ++j) {
      const double d = e - std::log(std::max(values(j), 1e-12));
      sum += G(j - 1, t) = std::exp(-d * d / (2 * s * s));
    }
    G.col(t) /= sum;
  }
  Eigen::MatrixXd D = Phi.rightCols(k - 1).array().square().matrix() * G;
  for (Eigen::Index t = 0; t < D.cols(); ++t) {
    const double norm = std::sqrt(D.col(t).dot(mass.asDiagonal() * D.col(t)));
    if (norm > 0) D.col(t) /= norm;
  }
  return D;
}

/// Reduced multiplication operator of d: Phi^T M diag(d) Phi (k x k, symmetric).
inline Eigen::MatrixXd multiplication_operator(const Eigen::MatrixXd& Phi, const SMF::Vector& mass,
                                               const Eigen::VectorXd& d) {
  return Phi.transpose() * (mass.cwiseProduct(d)).asDiagonal() * Phi;
}

/// Per face: unit normal n_f, area A_f and the gradients of the three hat functions,
/// grad phi_c = n_f x (x_{c+2} - x_{c+1}) / (2 A_f) (constant on the face).
struct Face_gradients {
  SMF::Vertex_matrix normal;       // F x 3
  Eigen::VectorXd area;            // F
  std::vector<Eigen::Matrix3d> grad;  // per face, row c = grad phi_c
};

inline Face_gradients face_gradients(const SMF::Discrete_geometry& g) {
  const SMF::Vertex_matrix& V = g.positions();
  const SMF::Face_matrix& F = g.faces();
  Face_gradients out;
  out.normal.resize(F.rows(), 3);
  out.area.resize(F.rows());
  out.grad.resize(std::size_t(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::RowVector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::RowVector3d cr = (b - a).cross(c - a);
    const double twice = cr.norm();
    const Eigen::RowVector3d n = cr / twice;
    out.normal.row(f) = n;
    out.area(f) = twice / 2;
    const Eigen::RowVector3d p[3] = {a, b, c};
    for (int k = 0; k < 3; ++k) out.grad[std::size_t(f)].row(k) = n.cross(p[(k + 2) % 3] - p[(k + 1) % 3]) / twice;
  }
  return out;
}

/// Reduced orientation operator of d (Ren et al. 2018), k x k: the Galerkin matrix of
/// f -> <n x grad d, grad f>, O_ij = sum_f A_f mean_f(phi_i) <n_f x grad d_f, grad phi_j,f>.
/// Under an orientation-reversing isometry it changes sign.
inline Eigen::MatrixXd orientation_operator(const SMF::Discrete_geometry& g, const Face_gradients& fg,
                                            const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& face_mean_Phi,
                                            const Eigen::VectorXd& d) {
  const SMF::Face_matrix& F = g.faces();
  const Eigen::Index k = Phi.cols();
  Eigen::MatrixXd W(F.rows(), k);  // (op phi_j) on each face, times the face area
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Matrix3d& G = fg.grad[std::size_t(f)];
    const Eigen::RowVector3d grad_d = d(F(f, 0)) * G.row(0) + d(F(f, 1)) * G.row(1) + d(F(f, 2)) * G.row(2);
    const Eigen::RowVector3d v = fg.normal.row(f).cross(grad_d);
    W.row(f) = fg.area(f) * (v.dot(G.row(0)) * Phi.row(F(f, 0)) + v.dot(G.row(1)) * Phi.row(F(f, 1)) +
                             v.dot(G.row(2)) * Phi.row(F(f, 2)));
  }
  return face_mean_Phi.transpose() * W;
}

/// Mean of each column of Phi over each face's three vertices (F x k).
inline Eigen::MatrixXd face_means(const SMF::Face_matrix& F, const Eigen::MatrixXd& Phi) {
  Eigen::MatrixXd out(F.rows(), Phi.cols());
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    out.row(f) = (Phi.row(F(f, 0)) + Phi.row(F(f, 1)) + Phi.row(F(f, 2))) / 3.0;
  return out;
}

/// One commutativity term |C P - Q C|^2 with its weight (P on the target, Q on the template).
struct Commutativity_term {
  Eigen::MatrixXd P, Q;
  double weight;
};

// H += s * kron(X, Y) on the column-major vec(C), C k x k: block (j, j') += s X(j, j') Y.
inline void add_kronecker(Eigen::MatrixXd& H, double s, const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y) {
  const Eigen::Index k = X.rows();
  for (Eigen::Index jp = 0; jp < k; ++jp)
    for (Eigen::Index j = 0; j < k; ++j)
      if (X(j, jp) != 0) H.block(j * k, jp * k, k, k).noalias() += (s * X(j, jp)) * Y;
}

/// The functional map C (k x k, target coefficients to template coefficients) minimizing
///   |C A - B|^2 + w_lap sum_ij (lx_i - ly_j)^2 C_ij^2 / |(lx_i - ly_j)^2|_F
///   + sum_terms w |C P - Q C|^2 + ridge |C|^2
/// (A, B: k x q descriptor coefficients of the target and the template), by its normal
/// equations on vec(C): a dense k^2 x k^2 Cholesky solve, O(k^6 / 3).
inline Eigen::MatrixXd fit_functional_map(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                          const Eigen::VectorXd& lx, const Eigen::VectorXd& ly, double w_lap,
                                          const std::vector<Commutativity_term>& terms, double ridge) {
  const Eigen::Index k = A.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(k, k);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(k * k, k * k);
  add_kronecker(H, 1.0, A * A.transpose(), I);
  Eigen::MatrixXd lap(k, k);
  for (Eigen::Index j = 0; j < k; ++j)
    for (Eigen::Index i = 0; i < k; ++i) lap(i, j) = std::pow(lx(i) - ly(j), 2);
  const double lap_norm = lap.norm();
  if (lap_norm > 0) lap /= lap_norm;
  for (Eigen::Index j = 0; j < k; ++j)
    for (Eigen::Index i = 0; i < k; ++i) H(i + k * j, i + k * j) += w_lap * lap(i, j) + ridge;
  for (const Commutativity_term& t : terms) {
    // (P^T (x) I - I (x) Q)^T (P^T (x) I - I (x) Q) = P P^T (x) I - P (x) Q - P^T (x) Q^T + I (x) Q^T Q
    add_kronecker(H, t.weight, t.P * t.P.transpose(), I);
    add_kronecker(H, -t.weight, t.P, t.Q);
    add_kronecker(H, -t.weight, t.P.transpose(), t.Q.transpose());
    for (Eigen::Index j = 0; j < k; ++j) H.block(j * k, j * k, k, k).noalias() += t.weight * (t.Q.transpose() * t.Q);
  }
  const Eigen::MatrixXd rhs = B * A.transpose();
  const Eigen::VectorXd c = H.llt().solve(Eigen::Map<const Eigen::VectorXd>(rhs.data(), k * k));
  return Eigen::Map<const Eigen::MatrixXd>(c.data(), k, k);
}

/// The pointwise map of a functional map C (target to template coefficients): template vertex
/// x goes to the target vertex y whose row of Phi_Y C^T is nearest to Phi_X(x, :); `queries`
/// = Phi_X, `candidates` = Phi_Y C^T. Brute force by blocked matrix products (with k up to
/// ~150 dimensions a kd-tree visits nearly every point): O(n_X n_Y k).
inline std::vector<int> pointwise_map(const Eigen::MatrixXd& queries, const Eigen::MatrixXd& candidates) {
  const Eigen::Index n_X = queries.rows(), n_Y = candidates.rows();
  const Eigen::VectorXd y_norms = candidates.rowwise().squaredNorm();
  std::vector<int> out(std::size_t(n_X), 0);
  constexpr Eigen::Index block = 256;
  const std::size_t blocks = std::size_t((n_X + block - 1) / block);
  parallel_for(blocks, [&](std::size_t b) {
    const Eigen::Index begin = Eigen::Index(b) * block, rows = std::min(block, n_X - begin);
    Eigen::MatrixXd D = candidates * queries.middleRows(begin, rows).transpose();  // n_Y x rows
    D = (-2 * D).colwise() + y_norms;
    for (Eigen::Index r = 0; r < rows; ++r) {
      Eigen::Index best;
      D.col(r).minCoeff(&best);
      out[std::size_t(begin + r)] = int(best);
    }
  });
  return out;
}

/// The functional map of a pointwise map S (template vertex -> target vertex), k x k:
/// C = Phi_X^T M_X Pi_S Phi_Y, first k columns of both bases.
inline Eigen::MatrixXd functional_map_of(const std::vector<int>& S, const Eigen::MatrixXd& Phi_X,
                                         const SMF::Vector& mass_X, const Eigen::MatrixXd& Phi_Y, Eigen::Index k) {
  Eigen::MatrixXd rows(Eigen::Index(S.size()), k);
  for (std::size_t x = 0; x < S.size(); ++x) rows.row(Eigen::Index(x)) = Phi_Y.row(S[x]).head(k);
  return Phi_X.leftCols(k).transpose() * mass_X.asDiagonal() * rows;
}

}  // namespace internal
}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
