// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_IMPLICIT_EULER_FLOW_H
#define CGAL_SURFACE_MESH_FLOWS_IMPLICIT_EULER_FLOW_H

#include <CGAL/Surface_mesh_flows/internal/Flow_driver.h>
#include <CGAL/Surface_mesh_flows/internal/Normal_corrected_step.h>
#include <CGAL/Surface_mesh_flows/internal/Sparse_solver.h>

#include <Eigen/SparseLU>

namespace CGAL {
namespace Surface_mesh_flows {
namespace internal {

// Solves (ML + dt A) X' = ML X - dt B by conjugate gradients on P x 3 fields, preconditioned
// by (ML)^-1 (the prior's own inverse): for priors that are identity plus low rank, such as the
// quasi-rigid one, no sparse matrix exists. ML + dt A is SPD, so CG applies.
template <class Prior>
bool matrix_free_implicit_step(const Discrete_geometry& g, const Prior& prior,
                               const Sparse_matrix& A, const Vertex_matrix& B, double dt,
                               const Flow_options& options, Vertex_matrix& X) {
  const Vertex_matrix& X0 = g.positions();
  auto op = [&](const Vertex_matrix& v) {
    Vertex_matrix out;
    prior.apply(g, v, out);
    return Vertex_matrix(out + dt * (A * v));
  };
  Vertex_matrix rhs;
  prior.apply(g, X0, rhs);
  rhs -= dt * B;
  X = X0;
  Vertex_matrix r = rhs - op(X), z, p, Ap;
  prior.apply_inverse(g, r, z);
  p = z;
  double rz = (r.array() * z.array()).sum();
  const double stop = options.cg_tolerance * options.cg_tolerance * rhs.squaredNorm();
  for (int k = 0; k < options.cg_max_iterations; ++k) {
    if (r.squaredNorm() <= stop) return true;
    Ap = op(p);
    const double pAp = (p.array() * Ap.array()).sum();
    if (!(pAp > 0)) return r.squaredNorm() <= stop;  // not SPD (degenerate mesh): give up
    const double alpha = rz / pAp;
    X += alpha * p;
    r -= alpha * Ap;
    prior.apply_inverse(g, r, z);
    const double rz_new = (r.array() * z.array()).sum();
    p = z + (rz_new / rz) * p;
    rz = rz_new;
  }
  return r.squaredNorm() <= 1e4 * stop;
}

// Dirichlet conditions X'_i = X_i on the fixed vertices of S X' = rhs, keeping S symmetric:
// the fixed rows and columns become those of the identity, the columns' products with X_i move
// to the right-hand side of the free rows (S_ff X'_f = rhs_f - S_fc X_c).
inline void fix_vertices(Sparse_matrix& S, Vertex_matrix& rhs, const std::vector<bool>& fixed,
                         const Vertex_matrix& X) {
  for (int k = 0; k < S.outerSize(); ++k)
    for (Sparse_matrix::InnerIterator it(S, k); it; ++it) {
      const auto i = it.row(), j = it.col();
      if (!fixed[std::size_t(i)] && !fixed[std::size_t(j)]) continue;
      if (!fixed[std::size_t(i)]) rhs.row(i) -= it.value() * X.row(j);
      it.valueRef() = i == j ? 1.0 : 0.0;
    }
  S.prune(0.0);
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    if (fixed[std::size_t(i)]) {
      if (S.coeff(i, i) != 1.0) S.coeffRef(i, i) = 1.0;  // a vertex on no face has no diagonal entry
      rhs.row(i) = X.row(i);
    }
}

}  // namespace internal

/// Implicit (linearized) Euler flow (SPEC 1, eq. 3.12). With the energy linearized at the
/// current state, dE/dX(X') ~ A X' + B (A P x P, symmetric positive semi-definite, acting on
/// each coordinate), each step solves
///   (ML + dt A) X' = ML X - dt B            priors with a sparse metric ML (`metric_matrix`)
///   (Id + dt G A) X' = X - dt G B           priors with an explicit sparse G = (ML)^-1
///                                           (`inverse_matrix`, 3P x 3P interleaved); when G
///                                           = M^-1 - c N K N^T (`normal_correction`) and no
///                                           solver is given, through P unknowns by GMRES
///                                           around the factor of M + dt A (to `cg_tolerance`)
///   CG on (ML + dt A) X' = ML X - dt B      other priors (matrix-free, needs `apply`)
/// Implicit steps are stable for large dt; with `require_energy_decrease` (default) a step that
/// increases the energy is shortened and retried, and the nominal dt is restored afterwards.
/// `options.fixed_vertices` holds vertices in place (metric form only).
///
/// \tparam Energy a model of `FlowEnergy` with `linearization()`
/// \tparam Prior a model of `FlowPrior` with `metric_matrix()`, `inverse_matrix()` or `apply()`
/// \param np `number_of_iterations` (1000), `visitor`, `do_self_intersection_tests` (false),
///        `sparse_linear_solver`: CGAL solver traits for the sparse system (default
///        `Sparse_cholesky` for the symmetric metric form, Jacobi-BiCGSTAB for the inverse form)
template <class Energy, class Prior, class NamedParameters = parameters::Default_named_parameters>
Flow_result implicit_euler_flow(Discrete_geometry& geometry, const Energy& energy, Prior& prior,
                                const Flow_options& options = Flow_options(),
                                const NamedParameters& np = parameters::default_values()) {
  static_assert(internal::has_linearization<Energy>::value,
                "implicit_euler_flow needs an energy with linearization(geometry, A, B)");
  static_assert(internal::has_metric_matrix<Prior>::value ||
                    internal::has_inverse_matrix<Prior>::value || internal::has_apply<Prior>::value,
                "implicit_euler_flow needs a prior with metric_matrix(), inverse_matrix() or apply()");
  const bool fixing = !options.fixed_vertices.empty();
  if (fixing && (!internal::has_metric_matrix<Prior>::value ||
                 options.fixed_vertices.size() != std::size_t(geometry.number_of_vertices())))
    throw Invalid_input("implicit Euler flow: fixed_vertices needs a prior with a sparse metric and one flag per vertex");
  internal::Flow_driver<NamedParameters> driver(geometry, options, np);
  Flow_result& result = driver.result();
  double E = energy.value(geometry);
  if (!driver.start(E)) return result;
  double nominal_dt = options.time_step;
  Vertex_matrix X = geometry.positions(), trial, B;
  Sparse_matrix A;
  using Given_solver = typename internal::Solver_from_parameters<NamedParameters, void>::type;
  constexpr bool normal_corrected = internal::has_normal_correction<Prior>::value && std::is_void<Given_solver>::value;
  internal::Normal_corrected_step normal_corrected_step;
  while (result.iterations < driver.max_iterations()) {
    prior.update(geometry);
    if (internal::update_energy(energy, geometry)) E = energy.value(geometry);
    energy.linearization(geometry, A, B);
    if (nominal_dt <= 0 || options.gradient_tolerance > 0) {
      Vertex_matrix dE, velocity;
      energy.differential(geometry, dE);
      prior.apply_inverse(geometry, dE, velocity);
      result.final_gradient_norm = std::sqrt(std::max(0.0, (dE.array() * velocity.array()).sum()));
      if (nominal_dt <= 0) nominal_dt = driver.automatic_step(geometry, velocity);
      if (!(nominal_dt > 0) || result.final_gradient_norm <= options.gradient_tolerance) {
        result.status = Flow_status::converged_gradient;
        break;
      }
    }
    // Everything that does not depend on dt is assembled once per step.
    Sparse_matrix metric, G, GA;
    Vertex_matrix GB;
    Normal_correction correction;
    if constexpr (internal::has_metric_matrix<Prior>::value) {
      metric = prior.metric_matrix(geometry);
    } else if constexpr (normal_corrected) {
      correction = prior.normal_correction(geometry);
    } else if constexpr (internal::has_inverse_matrix<Prior>::value) {
      G = prior.inverse_matrix(geometry);
      std::vector<Eigen::Triplet<double>> t;
      for (int k = 0; k < A.outerSize(); ++k)
        for (Sparse_matrix::InnerIterator it(A, k); it; ++it)
          for (int c = 0; c < 3; ++c) t.emplace_back(3 * it.row() + c, 3 * it.col() + c, it.value());
      Sparse_matrix A3(3 * A.rows(), 3 * A.cols());
      A3.setFromTriplets(t.begin(), t.end());
      GA = G * A3;
      Eigen::Map<const Vector> b(B.data(), B.size());
      GB.resize(B.rows(), 3);
      Eigen::Map<Vector>(GB.data(), GB.size()) = G * b;
    }
    double dt = nominal_dt;
    bool accepted = false, solved = true;
    double trial_energy = E;
    for (int r = 0; r <= options.max_step_reductions && !accepted; ++r) {
      geometry.set_positions(X);
      if constexpr (internal::has_metric_matrix<Prior>::value) {
        using Solver = typename internal::Solver_from_parameters<
            NamedParameters, internal::Default_symmetric_solver>::type;
        internal::Factored_matrix<Solver> system(
            internal::Solver_from_parameters<NamedParameters,
                                             internal::Default_symmetric_solver>::get(np));
        Vertex_matrix rhs = metric * X - dt * B;
        Sparse_matrix S = metric + dt * A;
        if (fixing) internal::fix_vertices(S, rhs, options.fixed_vertices, X);
        solved = system.factor(S) && system.solve(rhs, trial);
      } else if constexpr (normal_corrected) {
        solved = normal_corrected_step.solve(geometry, A, B, dt, correction.weight, correction.averaging,
                                             options.cg_tolerance, options.cg_max_iterations, trial);
      } else if constexpr (internal::has_inverse_matrix<Prior>::value) {
        using Solver = typename internal::Solver_from_parameters<
            NamedParameters, internal::Default_general_solver>::type;
        internal::Factored_matrix<Solver> system(
            internal::Solver_from_parameters<NamedParameters,
                                             internal::Default_general_solver>::get(np));
        Sparse_matrix S = dt * GA;
        for (Eigen::Index i = 0; i < S.rows(); ++i) S.coeffRef(i, i) += 1.0;
        Vertex_matrix rhs = X - dt * GB;
        Eigen::Map<const Vector> b(rhs.data(), rhs.size());
        Eigen::MatrixXd bb = b, xx;
        solved = system.factor(S) && system.solve(bb, xx);
        if (solved) {
          trial.resize(X.rows(), 3);
          Eigen::Map<Vector>(trial.data(), trial.size()) = xx.col(0);
        }
      } else {
        solved = internal::matrix_free_implicit_step(geometry, prior, A, B, dt, options, trial);
      }
      if (!solved) {
        result.status = Flow_status::solver_failed;
        break;
      }
      geometry.set_positions(trial);
      trial_energy = energy.value(geometry);
      accepted = std::isfinite(trial_energy) &&
                 (!options.require_energy_decrease || trial_energy <= E) &&
                 driver.guard_accepts(trial, geometry.faces());
      if (!accepted) {
        dt *= options.step_shrink;
        ++result.rejected_steps;
      }
    }
    if (!accepted) {
      geometry.set_positions(X);
      if (solved) result.status = Flow_status::stalled;
      break;
    }
    X.swap(trial);
    const double old_energy = E;
    E = trial_energy;
    if (driver.accept(X, old_energy, E, dt, result.final_gradient_norm)) break;
  }
  result.final_energy = E;
  return result;
}

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
