// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_VOLUMETRIC_ISOMETRIC_PRIOR_H
#define CGAL_SURFACE_MESH_FLOWS_VOLUMETRIC_ISOMETRIC_PRIOR_H

#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>
#include <CGAL/Surface_mesh_flows/Quasi_rigid_prior.h>
#include <CGAL/Surface_mesh_flows/internal/Lagged_edge_metric.h>
#include <CGAL/Surface_mesh_flows/internal/tetrahedralize_interior.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

namespace CGAL {
namespace Surface_mesh_flows {

/// Settings of `Volumetric_isometric_prior`.
struct Volumetric_isometric_options {
  /// lambda: stiffness of the tetrahedron edges, on the scale of `Quasi_isometric_options`'
  /// `relative_to_area` stiffness (a uniform strain costs about as much in both).
  double stiffness = 0.1;
  /// lR: rigid motions move 1/lR times faster (1: as fast as in L2).
  double rigid_penalty = 1e-3;
  /// Interior masses: this fraction of the tetrahedra volumes' lumped share, converted to area
  /// units by A / V (so 1 would make the interior weigh about as much as the surface).
  double interior_mass = 0.01;
  /// TetGen's radius-edge ratio bound (switch q; >= 1, smaller is better shaped, more vertices).
  double tetrahedron_quality = 2.0;
  /// TetGen's volume bound (switch a) as a fraction of the enclosed volume; 0: none.
  double max_tetrahedron_volume = 0;
  /// Lagged factorization, as `Quasi_isometric_options::refactor_tolerance` (over all tetrahedron edges).
  double refactor_tolerance = 0.05;
};

/// Volumetric isometric prior (SPEC 2.7, text chapter 5): the template's interior is
/// tetrahedralized (TetGen, the surface kept as it is) and the quasi-isometric term is applied
/// to every tetrahedron edge. With the P surface vertices first and the I interior ones after,
/// on the N = P + I tetrahedral mesh:
///   <U,V> = sum_i m_i u_i.v_i + sum_tet edges c_ij [(u_i-u_j).d_ij] [(v_i-v_j).d_ij]
///   c_ij = lambda (A^2 / V) V_ij / |d_ij|^4,  V_ij = sum of |tet| / 6 over the tetrahedra at ij
/// (so the sum is lambda (A^2/V) times a volume integral of the squared strain along edges, the
/// same for any tetrahedralization of the volume, scale invariant); m_i = the surface lumped mass
/// on surface vertices, `interior_mass` (A/V) sum |tet|/4 on interior ones. The energy gradient is
/// zero on interior vertices, so the surface velocity is the surface rows of the solve
///   ML [v_S; v_I] = [dE; 0],  i.e.  v_S = S^-1 dE,  S = ML_SS - ML_SI ML_II^-1 ML_IS
/// (the interior eliminated inside the prior: the FlowPrior interface is the surface's P x 3
/// fields). Rigid motions are made cheap as in `Quasi_isometric_prior` (`rigid_penalty`, by a
/// rank-6 Woodbury update of S). Distances through the volume are kept, which the surface prior
/// cannot: a limb bent by stretching only the surface near a joint also compresses the
/// tetrahedra across it.
///
/// Interior positions are carried by the prior: at each `update()` the interior follows the
/// surface's change since the last update by its rigid fit, plus the interior displacement of
/// least metric energy given the surface's residual displacement, -ML_II^-1 ML_IS dX_S, which is
/// exactly the interior rows of the flow's own step X - dt v for explicit steps and keeps the
/// interior inside for any other change (implicit steps, exact rigid moves). Re-solving them from
/// scratch would need a rest-shape energy (nonlinear); carrying costs one interior solve.
/// ML is factored as in `Quasi_isometric_prior` (symbolic once, numeric lagged, rotated with the
/// rigid fit in between), together with its interior block ML_II.
///
/// A model of `FlowPrior` with `apply()` and `move()`. Construction tetrahedralizes once (TetGen);
/// each `apply_inverse()` is one solve on 3N unknowns, `apply()` one on the 3I interior ones.
/// \throws Invalid_input (from the constructor) for a template that is not closed, intersects
///         itself, or that TetGen cannot tetrahedralize
class Volumetric_isometric_prior {
public:
  Volumetric_isometric_prior(const Discrete_geometry& rest, Volumetric_isometric_options options = {})
      : options_(options),
        mover_(Quasi_rigid_penalties{valid_penalty(options.rigid_penalty), valid_penalty(options.rigid_penalty), 1.0}) {
    if (!(options_.stiffness > 0) || !(options_.rigid_penalty > 0 && options_.rigid_penalty <= 1) ||
        !(options_.interior_mass > 0) || !(options_.refactor_tolerance >= 0))
      throw Invalid_input(
          "volumetric prior: stiffness and interior mass must be > 0, rigid penalty in (0, 1], refactor "
          "tolerance >= 0");
    const double volume = std::abs(rest.volume());
    const internal::Interior_tetrahedralization t = internal::tetrahedralize_interior(
        rest.positions(), rest.faces(), options_.tetrahedron_quality, options_.max_tetrahedron_volume * volume);
    P_ = rest.number_of_vertices();
    tetrahedra_ = t.tetrahedra;
    positions_ = t.points;
    surface_ = rest.positions();
    std::set<std::pair<int, int>> edges;
    for (Eigen::Index k = 0; k < tetrahedra_.rows(); ++k)
      for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b)
          edges.emplace(std::min(tetrahedra_(k, a), tetrahedra_(k, b)), std::max(tetrahedra_(k, a), tetrahedra_(k, b)));
    metric_.set_structure(positions_.rows(), std::vector<std::pair<int, int>>(edges.begin(), edges.end()), P_);
  }

  void update(const Discrete_geometry& g) {
    if (g.number_of_vertices() != P_)
      throw Invalid_input("volumetric prior: the geometry has " + std::to_string(g.number_of_vertices()) +
                          " vertices, the tetrahedralized template " + std::to_string(P_));
    carry_interior(g);
    const Vector w = full_masses(g);
    if (metric_.needs_factorization(positions_, w, options_.refactor_tolerance))
      metric_.factor(positions_, edge_coefficients(g), w);
    metric_.track(positions_, w);
    rigid_.reset(g.positions(), g.mass(), options_.rigid_penalty, [&](const Vertex_matrix& v) { return schur(v); });
    mover_.update(g);
  }

  /// out = S^-1 dE + (1/lR - 1) Pi_R M^-1 dE (surface rows of the full solve)
  void apply_inverse(const Discrete_geometry&, const Vertex_matrix& dE, Vertex_matrix& out) const {
    out = full_velocity(dE).topRows(P_);
    rigid_.add_to_inverse(dE, out);
  }
  /// out = the inverse of `apply_inverse` applied to v (S v, Woodbury-corrected)
  void apply(const Discrete_geometry&, const Vertex_matrix& v, Vertex_matrix& out) const {
    out = schur(v);
    rigid_.add_to_metric(v, out);
  }
  /// Explicit steps: the rigid part of v as an exact rigid motion (`Quasi_rigid_prior::move()`).
  void move(const Vertex_matrix& X, const Vertex_matrix& v, double dt, Vertex_matrix& out) const {
    mover_.move(X, v, dt, out);
  }

  /// The velocity of all N vertices for a surface differential: ML^-1 [dE; 0] (without the rigid
  /// amplification), (P + I) x 3.
  Vertex_matrix full_velocity(const Vertex_matrix& dE) const {
    Vertex_matrix b = Vertex_matrix::Zero(positions_.rows(), 3);
    b.topRows(P_) = dE;
    return metric_.solve(b);
  }
  /// The current operator ML on all N vertices applied to v ((P + I) x 3).
  Vertex_matrix full_metric_times(const Vertex_matrix& v) const { return metric_.multiply(v); }
  /// ML at the last factorization, 3N x 3N interleaved (surface vertices first).
  const Sparse_matrix& factored_metric_matrix() const { return metric_.factored_matrix(); }

  /// Surface then interior vertex positions, as carried at the last `update()`.
  const Vertex_matrix& positions() const { return positions_; }
  const internal::Tetrahedron_matrix& tetrahedra() const { return tetrahedra_; }
  const std::vector<std::pair<int, int>>& edges() const { return metric_.edges(); }
  Eigen::Index number_of_surface_vertices() const { return P_; }
  Eigen::Index number_of_interior_vertices() const { return positions_.rows() - P_; }
  int factorizations() const { return metric_.factorizations(); }
  const Volumetric_isometric_options& options() const { return options_; }

private:
  static double valid_penalty(double p) { return p > 0 && p <= 1 ? p : 1.0; }

  // S v = (A [v; w])_S with w = -A_II^-1 (A [v; 0])_I.
  Vertex_matrix schur(const Vertex_matrix& v) const {
    Vertex_matrix full = Vertex_matrix::Zero(positions_.rows(), 3);
    full.topRows(P_) = v;
    const Eigen::Index I = positions_.rows() - P_;
    if (I > 0) full.bottomRows(I) = -metric_.solve_interior(metric_.multiply(full).bottomRows(I));
    return metric_.multiply(full).topRows(P_);
  }

  void carry_interior(const Discrete_geometry& g) {
    const Vertex_matrix& X = g.positions();
    const Eigen::Index I = positions_.rows() - P_;
    const internal::Rigid_fit fit(surface_, X, g.mass());
    positions_.topRows(P_) = X;
    if (I > 0) {
      positions_.bottomRows(I) = fit(Vertex_matrix(positions_.bottomRows(I)));
      if (metric_.factorizations() > 0) {
        metric_.track(positions_, full_masses(g));
        Vertex_matrix displacement = Vertex_matrix::Zero(positions_.rows(), 3);
        displacement.topRows(P_) = X - fit(surface_);
        positions_.bottomRows(I) -= metric_.solve_interior(metric_.multiply(displacement).bottomRows(I));
      }
    }
    surface_ = X;
  }

  // Surface lumped masses, then interior_mass (A/V) sum |tet|/4.
  Vector full_masses(const Discrete_geometry& g) const {
    Vector m = Vector::Zero(positions_.rows());
    m.head(P_) = g.mass();
    const Vector volumes = tetrahedron_volumes();
    const double scale = options_.interior_mass * g.area() / volumes.sum();
    for (Eigen::Index k = 0; k < tetrahedra_.rows(); ++k)
      for (int a = 0; a < 4; ++a)
        if (tetrahedra_(k, a) >= P_) m(tetrahedra_(k, a)) += scale * volumes(k) / 4;
    return m;
  }

  Vector tetrahedron_volumes() const {
    Vector v(tetrahedra_.rows());
    for (Eigen::Index k = 0; k < tetrahedra_.rows(); ++k) {
      const Eigen::RowVector3d a = positions_.row(tetrahedra_(k, 0));
      v(k) = std::abs((positions_.row(tetrahedra_(k, 1)) - a)
                          .dot((positions_.row(tetrahedra_(k, 2)) - a).cross(positions_.row(tetrahedra_(k, 3)) - a))) / 6;
    }
    return v;
  }

  // c_e = lambda (A^2/V) V_e / |d_e|^4, V_e = sum |tet|/6 over the tetrahedra at e.
  Vector edge_coefficients(const Discrete_geometry& g) const {
    const auto& edges = metric_.edges();
    const Vector volumes = tetrahedron_volumes();
    std::map<std::pair<int, int>, double> share;  // ordered as the edges (built from an ordered set)
    for (Eigen::Index k = 0; k < tetrahedra_.rows(); ++k)
      for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b)
          share[{std::min(tetrahedra_(k, a), tetrahedra_(k, b)), std::max(tetrahedra_(k, a), tetrahedra_(k, b))}] +=
              volumes(k) / 6;
    const double scale = options_.stiffness * g.area() * g.area() / volumes.sum();
    Vector c(Eigen::Index(edges.size()));
    Eigen::Index e = 0;
    for (const auto& [edge, v] : share) {
      const double l2 = (positions_.row(edge.first) - positions_.row(edge.second)).squaredNorm();
      c(e++) = scale * v / (l2 * l2);
    }
    return c;
  }

  Volumetric_isometric_options options_;
  Eigen::Index P_ = 0;
  internal::Tetrahedron_matrix tetrahedra_;
  Vertex_matrix positions_;  // surface then interior
  Vertex_matrix surface_;    // the surface at the last update
  internal::Lagged_edge_metric<> metric_;
  internal::Rigid_amplification rigid_;
  Quasi_rigid_prior mover_;
};

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
