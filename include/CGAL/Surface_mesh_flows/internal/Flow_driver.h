// SPDX-License-Identifier: LGPL-3.0-or-later
// What both integrators share: named-parameter extraction, the visitor, the guard, the stop
// rules and the bookkeeping of the result.
#ifndef CGAL_SURFACE_MESH_FLOWS_INTERNAL_FLOW_DRIVER_H
#define CGAL_SURFACE_MESH_FLOWS_INTERNAL_FLOW_DRIVER_H

#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>
#include <CGAL/Surface_mesh_flows/Flow_options.h>
#include <CGAL/Surface_mesh_flows/internal/Self_intersection_guard.h>
#include <CGAL/Surface_mesh_flows/internal/face_cotangents.h>

#include <CGAL/Named_function_parameters.h>

#include <cmath>
#include <memory>
#include <type_traits>
#include <utility>

namespace CGAL {
namespace Surface_mesh_flows {
namespace internal {

struct No_flow_visitor {
  bool operator()(const Flow_step&) const { return true; }
};

template <class Energy, class = void>
struct has_linearization : std::false_type {};
template <class Energy>
struct has_linearization<Energy, std::void_t<decltype(std::declval<const Energy&>().linearization(
    std::declval<const Discrete_geometry&>(), std::declval<Sparse_matrix&>(),
    std::declval<Vertex_matrix&>()))>> : std::true_type {};

template <class Energy, class = void>
struct has_update : std::false_type {};
template <class Energy>
struct has_update<Energy, std::void_t<decltype(std::declval<const Energy&>().update(
    std::declval<const Discrete_geometry&>()))>> : std::true_type {};

/// Lets an energy with `update(g)` re-fix at an accepted state what it holds fixed between
/// states (the distances' nearest neighbourhoods); true when it did, so that the caller
/// re-evaluates the energy there.
template <class Energy>
bool update_energy(const Energy& energy, const Discrete_geometry& g) {
  if constexpr (has_update<Energy>::value) {
    energy.update(g);
    return true;
  } else {
    return false;
  }
}

template <class Prior, class = void>
struct has_metric_matrix : std::false_type {};
template <class Prior>
struct has_metric_matrix<Prior, std::void_t<decltype(std::declval<const Prior&>().metric_matrix(
    std::declval<const Discrete_geometry&>()))>> : std::true_type {};

template <class Prior, class = void>
struct has_inverse_matrix : std::false_type {};
template <class Prior>
struct has_inverse_matrix<Prior, std::void_t<decltype(std::declval<const Prior&>().inverse_matrix(
    std::declval<const Discrete_geometry&>()))>> : std::true_type {};

template <class Prior, class = void>
struct has_normal_correction : std::false_type {};
template <class Prior>
struct has_normal_correction<Prior, std::void_t<decltype(std::declval<const Prior&>().normal_correction(
    std::declval<const Discrete_geometry&>()))>> : std::true_type {};

template <class Prior, class = void>
struct has_move : std::false_type {};
template <class Prior>
struct has_move<Prior, std::void_t<decltype(std::declval<const Prior&>().move(
    std::declval<const Vertex_matrix&>(), std::declval<const Vertex_matrix&>(), 0.0,
    std::declval<Vertex_matrix&>()))>> : std::true_type {};

/// X' = X - dt v, or the prior's own `move(X, v, dt, X')` for the state X it was last updated
/// at (e.g. rigid components applied as exact rigid motions rather than linearized ones).
template <class Prior>
void move_along(const Prior& prior, const Vertex_matrix& X, const Vertex_matrix& velocity,
                double dt, Vertex_matrix& out) {
  if constexpr (has_move<Prior>::value)
    prior.move(X, velocity, dt, out);
  else
    out = X - dt * velocity;
}

template <class Prior, class = void>
struct has_apply : std::false_type {};
template <class Prior>
struct has_apply<Prior, std::void_t<decltype(std::declval<const Prior&>().apply(
    std::declval<const Discrete_geometry&>(), std::declval<const Vertex_matrix&>(),
    std::declval<Vertex_matrix&>()))>> : std::true_type {};

/// The solver traits type named by `sparse_linear_solver`, or `Default` when none is given.
template <class NamedParameters, class Default>
struct Solver_from_parameters {
  using Given = std::remove_cv_t<std::remove_reference_t<decltype(parameters::get_parameter(
      std::declval<const NamedParameters&>(), internal_np::sparse_linear_solver))>>;
  using type = std::conditional_t<std::is_same<Given, internal_np::Param_not_found>::value,
                                  Default, Given>;
  static type get(const NamedParameters& np) {
    return parameters::choose_parameter<type>(
        parameters::get_parameter(np, internal_np::sparse_linear_solver));
  }
};

template <class NamedParameters>
class Flow_driver {
  using Visitor = std::remove_cv_t<std::remove_reference_t<decltype(parameters::choose_parameter(
      parameters::get_parameter(std::declval<const NamedParameters&>(), internal_np::visitor),
      No_flow_visitor()))>>;

public:
  Flow_driver(const Discrete_geometry& g, const Flow_options& options, const NamedParameters& np)
      : options_(options),
        visitor_(parameters::choose_parameter(parameters::get_parameter(np, internal_np::visitor),
                                              No_flow_visitor())),
        max_iterations_(parameters::choose_parameter(
            parameters::get_parameter(np, internal_np::number_of_iterations), 1000)) {
    if (!(options.step_shrink > 0 && options.step_shrink < 1) || !(options.step_growth >= 1))
      throw Invalid_input("flow options: need 0 < step_shrink < 1 <= step_growth");
    if (options.time_step < 0 || !std::isfinite(options.time_step))
      throw Invalid_input("flow options: time_step must be >= 0 and finite");
    if (parameters::choose_parameter(
            parameters::get_parameter(np, internal_np::do_self_intersection_tests), false))
      guard_ = std::make_unique<Self_intersection_guard>(g.positions(), g.faces());
    smallest_face_area_ = 1e-12 * double_face_areas(g.positions(), g.faces()).mean();
  }

  const Flow_options& options() const { return options_; }
  int max_iterations() const { return max_iterations_; }
  Flow_result& result() { return result_; }

  /// Whether trial positions are acceptable: finite, no face collapsed (area below 1e-12 of
  /// the initial mean: the operators of such a state are meaningless even when the energy
  /// looks fine), and, with the guard, no new self-intersection.
  bool guard_accepts(const Vertex_matrix& X, const Face_matrix& F) {
    refused_for_contact_ = false;
    if (!X.allFinite() || double_face_areas(X, F).minCoeff() < smallest_face_area_) return false;
    refused_for_contact_ = guard_ && guard_->creates_new_intersection(X);
    return !refused_for_contact_;
  }

  /// After a refusal by the guard: raises in `constraint` (0 free, 1 sliding, 2 held) the
  /// vertices of the faces that would have met, by one level when `slide_first`, else to held;
  /// returns whether any was raised (a retry can then pass).
  bool constrain_contact_vertices(std::vector<char>& constraint, const Face_matrix& F, bool slide_first) const {
    if (!refused_for_contact_) return false;
    std::vector<char> raised(constraint.size(), 0);
    bool grew = false;
    for (const auto& pair : guard_->new_pairs())
      for (int f : {pair.first, pair.second})
        for (int k = 0; k < 3; ++k) {
          const std::size_t v = std::size_t(F(f, k));
          if (raised[v] || constraint[v] == 2) continue;
          raised[v] = 1;
          constraint[v] = slide_first ? char(constraint[v] + 1) : char(2);
          grew = true;
        }
    return grew;
  }

  /// Step size whose largest displacement along `velocity` is the option's share of the diagonal.
  double automatic_step(const Discrete_geometry& g, const Vertex_matrix& velocity) const {
    const double vmax = velocity.rowwise().norm().maxCoeff();
    if (!(vmax > 0)) return 0;
    return options_.initial_displacement * g.bounding_box_diagonal() / vmax;
  }

  /// Records the initial energy; false (status `diverged`) when it is not finite.
  bool start(double energy) {
    result_.initial_energy = result_.final_energy = energy;
    result_.status = std::isfinite(energy) ? Flow_status::max_iterations : Flow_status::diverged;
    return std::isfinite(energy);
  }

  /// Records an accepted step; returns true when the flow must stop (status set). The energy
  /// criterion is only tested on a step taken at its first trial length (`full_step`): a step
  /// shortened by the step control changes the energy little without being near a minimum.
  bool accept(const Vertex_matrix& positions, double old_energy, double new_energy, double dt,
              double gradient_norm, bool full_step = true) {
    if (guard_) guard_->accept_last_checked();
    ++result_.iterations;
    result_.time += dt;
    result_.final_energy = new_energy;
    result_.final_gradient_norm = gradient_norm;
    if (!visitor_(Flow_step{result_.iterations, new_energy, dt, result_.time, gradient_norm, &positions})) {
      result_.status = Flow_status::stopped_by_visitor;
      return true;
    }
    if (full_step && options_.relative_energy_tolerance > 0 &&
        std::abs(old_energy - new_energy) <=
            options_.relative_energy_tolerance * std::abs(old_energy)) {
      result_.status = Flow_status::converged_energy;
      return true;
    }
    return false;
  }

private:
  Flow_options options_;
  Visitor visitor_;
  int max_iterations_;
  std::unique_ptr<Self_intersection_guard> guard_;
  bool refused_for_contact_ = false;
  double smallest_face_area_ = 0;
  Flow_result result_;
};

}  // namespace internal
}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
