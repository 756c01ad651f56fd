// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_MATCHING_CURVE_CONSTRAINT_ENERGY_H
#define CGAL_SURFACE_MESH_MATCHING_CURVE_CONSTRAINT_ENERGY_H

#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>

#include <cmath>
#include <string>
#include <vector>

namespace CGAL {
namespace Surface_mesh_matching {

/// One curve constraint: the template vertices `template_vertices` (a chain or a point set on
/// the template) should lie on the curve sampled by the rows of `target_points` (m x 3, in the
/// coordinates of the surface the template flows onto), with weight `weight` > 0.
struct Curve_constraint {
  std::vector<int> template_vertices;
  Surface_mesh_flows::Vertex_matrix target_points;
  double weight = 1;
};

/// Curve constraints as a flow energy (SPEC 5, text 4.3.3): for each constraint k a
/// pseudo-Hausdorff distance (SPEC 3.1) between the n_k chain vertices x_i and the m_k curve
/// points y_j, every point with the same weight (1/n_k, 1/m_k):
///   d_ij = |x_i - y_j|^2 + eps^2,   f_i = (1/m) sum_j d_ij^-a,   g_j = (1/n) sum_i d_ij^-a
///   S = (1/n) sum_i 1/f_i + (1/m) sum_j 1/g_j,    D_k = S^(1/(2a)) - eps
///   E = sum_k w_k D_k
///   dD_k/dx_i = S^(1/(2a)-1) / (n m) sum_j d_ij^-(a+1) (f_i^-2 + g_j^-2) (x_i - y_j)
/// acting on the chain vertices only (the differential is zero elsewhere). Linearization as for
/// the pseudo-Hausdorff energy: dE/dx_i = A_ii x_i + B_i with A_ii = sum_j c_ij,
/// B_i = -sum_j c_ij y_j. The sums are all pairs (curves have a few hundred points), computed with
/// d_ij / eps^2 >= 1 so that no power overflows. A model of `FlowEnergy` with a linearization.
/// Cost per evaluation: O(sum_k n_k m_k).
class Curve_constraint_energy {
public:
  /// \param alpha a >= 1 (the text uses 2..4)  \param epsilon eps > 0, in the mesh's units
  explicit Curve_constraint_energy(std::vector<Curve_constraint> curves, double alpha = 2, double epsilon = 1)
      : curves_(std::move(curves)), alpha_(alpha), epsilon_(epsilon) {
    if (!(alpha >= 1) || !std::isfinite(alpha))
      throw Surface_mesh_flows::Invalid_input("curve constraints: alpha must be >= 1");
    if (!(epsilon > 0) || !std::isfinite(epsilon))
      throw Surface_mesh_flows::Invalid_input("curve constraints: epsilon must be positive");
    for (std::size_t k = 0; k < curves_.size(); ++k) {
      const Curve_constraint& c = curves_[k];
      const std::string name = "curve constraint " + std::to_string(k);
      if (c.template_vertices.empty() || c.target_points.rows() == 0)
        throw Surface_mesh_flows::Invalid_input(name + ": the template chain and the target curve must be non-empty");
      if (!(c.weight > 0) || !std::isfinite(c.weight))
        throw Surface_mesh_flows::Invalid_input(name + ": the weight must be positive");
      if (!c.target_points.allFinite())
        throw Surface_mesh_flows::Invalid_input(name + ": a target curve point is not finite");
      for (int v : c.template_vertices)
        if (v < 0) throw Surface_mesh_flows::Invalid_input(name + ": negative template vertex index");
    }
  }

  double value(const Surface_mesh_flows::Discrete_geometry& g) const {
    check(g);
    double e = 0;
    for (const Curve_constraint& c : curves_) e += c.weight * distance(g.positions(), c, nullptr);
    return e;
  }
  void differential(const Surface_mesh_flows::Discrete_geometry& g, Surface_mesh_flows::Vertex_matrix& dE) const {
    check(g);
    dE = Surface_mesh_flows::Vertex_matrix::Zero(g.number_of_vertices(), 3);
    Terms t{&dE, nullptr, nullptr};
    for (const Curve_constraint& c : curves_) distance(g.positions(), c, &t);
  }
  void linearization(const Surface_mesh_flows::Discrete_geometry& g, Surface_mesh_flows::Sparse_matrix& A,
                     Surface_mesh_flows::Vertex_matrix& B) const {
    check(g);
    Surface_mesh_flows::Vector diagonal = Surface_mesh_flows::Vector::Zero(g.number_of_vertices());
    B = Surface_mesh_flows::Vertex_matrix::Zero(g.number_of_vertices(), 3);
    Terms t{nullptr, &diagonal, &B};
    for (const Curve_constraint& c : curves_) distance(g.positions(), c, &t);
    A.resize(g.number_of_vertices(), g.number_of_vertices());
    std::vector<Eigen::Triplet<double>> triplets;
    for (Eigen::Index i = 0; i < diagonal.size(); ++i)
      if (diagonal(i) != 0) triplets.emplace_back(int(i), int(i), diagonal(i));
    A.setFromTriplets(triplets.begin(), triplets.end());
  }

  /// D_k of constraint k alone (unweighted), at positions `X`.
  double curve_distance(const Surface_mesh_flows::Vertex_matrix& X, std::size_t k) const {
    return distance(X, curves_.at(k), nullptr);
  }
  const std::vector<Curve_constraint>& curves() const { return curves_; }

private:
  struct Terms {
    Surface_mesh_flows::Vertex_matrix* gradient;  // += w dD/dx
    Surface_mesh_flows::Vector* diagonal;         // += A_ii
    Surface_mesh_flows::Vertex_matrix* offset;    // += B_i
  };

  void check(const Surface_mesh_flows::Discrete_geometry& g) const {
    for (std::size_t k = 0; k < curves_.size(); ++k)
      for (int v : curves_[k].template_vertices)
        if (v >= g.number_of_vertices())
          throw Surface_mesh_flows::Invalid_input("curve constraint " + std::to_string(k) + ": template vertex " +
                                                  std::to_string(v) + " is out of range (the mesh has " +
                                                  std::to_string(g.number_of_vertices()) + " vertices)");
  }

  // D of one constraint; with `terms`, also adds its weighted differential or linearization.
  double distance(const Surface_mesh_flows::Vertex_matrix& X, const Curve_constraint& c, Terms* terms) const {
    const Eigen::Index n = Eigen::Index(c.template_vertices.size()), m = c.target_points.rows();
    const double e2 = epsilon_ * epsilon_, a = alpha_;
    // q_ij = (d_ij / eps^2)^-a, in [0, 1]
    Eigen::MatrixXd q(n, m);
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::RowVector3d x = X.row(c.template_vertices[std::size_t(i)]);
      for (Eigen::Index j = 0; j < m; ++j)
        q(i, j) = std::pow(1 + (x - c.target_points.row(j)).squaredNorm() / e2, -a);
    }
    const Eigen::VectorXd f = q.rowwise().sum() / double(m);
    const Eigen::RowVectorXd gs = q.colwise().sum() / double(n);
    const double S = f.cwiseInverse().sum() / double(n) + gs.cwiseInverse().sum() / double(m);
    const double D = epsilon_ * std::pow(S, 1 / (2 * a)) - epsilon_;
    if (!terms) return D;
    // dD/dx_i = eps S^(1/(2a)-1) / (n m eps^2) sum_j q_ij (1 + d_ij/eps^2)^-1 (f_i^-2 + g_j^-2) (x_i - y_j)
    const double front = c.weight * epsilon_ * std::pow(S, 1 / (2 * a) - 1) / (double(n) * double(m) * e2);
    for (Eigen::Index i = 0; i < n; ++i) {
      const int v = c.template_vertices[std::size_t(i)];
      const Eigen::RowVector3d x = X.row(v);
      double sum = 0;
      Eigen::RowVector3d weighted = Eigen::RowVector3d::Zero();
      for (Eigen::Index j = 0; j < m; ++j) {
        const double r = 1 + (x - c.target_points.row(j)).squaredNorm() / e2;
        const double cij = front * q(i, j) / r * (1 / (f(i) * f(i)) + 1 / (gs(j) * gs(j)));
        sum += cij;
        weighted += cij * c.target_points.row(j);
      }
      if (terms->gradient) terms->gradient->row(v) += sum * x - weighted;
      if (terms->diagonal) (*terms->diagonal)(v) += sum;
      if (terms->offset) terms->offset->row(v) -= weighted;
    }
    return D;
  }

  std::vector<Curve_constraint> curves_;
  double alpha_, epsilon_;
};

}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
