// SPDX-License-Identifier: LGPL-3.0-or-later
// Matrix types, the result of a flow and the exception for invalid input, shared by the
// whole package.
#ifndef CGAL_SURFACE_MESH_FLOWS_FLOW_TYPES_H
#define CGAL_SURFACE_MESH_FLOWS_FLOW_TYPES_H

#include <CGAL/Deformable_shape_analysis/Invalid_input.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <stdexcept>
#include <string>

namespace CGAL {
namespace Surface_mesh_flows {

/// P x 3 matrix of vertex positions or of a vertex vector field, row i = vertex i. Row-major so
/// that the same memory is the interleaved 3P vector (x0 y0 z0 x1 ...) used by coupled priors.
using Vertex_matrix = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// F x 3 matrix of vertex indices, counter-clockwise seen from outside.
using Face_matrix = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Sparse_matrix = Eigen::SparseMatrix<double>;
using Vector = Eigen::VectorXd;

/// Thrown when an input violates a documented precondition (empty mesh, non-triangle face,
/// NaN coordinate, zero-area face, open mesh where a closed one is required, size mismatch).
/// The message names the problem. The library's one invalid-input type.
using Invalid_input = Deformable_shape_analysis::Invalid_input;

/// A prior's inverse of the form M^-1 - weight N K N^T (N the unit vertex normals as a 3P x P
/// block matrix, K = `averaging` sparse P x P): see `Volume_controlled_prior::normal_correction`.
struct Normal_correction {
  double weight = 0;
  Sparse_matrix averaging;
};

/// Why a flow stopped.
enum class Flow_status {
  converged_energy,    ///< relative energy change per step fell below the tolerance
  converged_gradient,  ///< prior-gradient norm fell below the tolerance
  max_iterations,      ///< iteration budget used up (not a failure)
  stopped_by_visitor,  ///< the visitor asked to stop
  stalled,             ///< no step reducing the energy could be found (step below minimum)
  diverged,            ///< the energy or the positions became non-finite
  solver_failed        ///< a linear solve failed
};

inline const char* to_string(Flow_status s) {
  switch (s) {
    case Flow_status::converged_energy: return "converged_energy";
    case Flow_status::converged_gradient: return "converged_gradient";
    case Flow_status::max_iterations: return "max_iterations";
    case Flow_status::stopped_by_visitor: return "stopped_by_visitor";
    case Flow_status::stalled: return "stalled";
    case Flow_status::diverged: return "diverged";
    case Flow_status::solver_failed: return "solver_failed";
  }
  return "unknown";
}

/// What a flow reports. On `diverged` or `solver_failed` the positions are left at the last
/// accepted step (the input mesh is untouched by the mesh-level functions).
struct Flow_result {
  Flow_status status = Flow_status::max_iterations;
  int iterations = 0;              ///< accepted steps
  int rejected_steps = 0;          ///< steps shortened by step control or the guard
  double initial_energy = 0;
  double final_energy = 0;
  double final_gradient_norm = 0;  ///< ||grad_L E||_L at the last evaluated state
  double time = 0;                 ///< flow time sum of accepted step sizes
  /// Whether the flow ended normally (converged, budget or visitor), not by a failure.
  bool ok() const {
    return status != Flow_status::stalled && status != Flow_status::diverged &&
           status != Flow_status::solver_failed;
  }
};

/// One accepted step, handed to the visitor.
struct Flow_step {
  int iteration;      ///< 1 for the first accepted step
  double energy;      ///< energy after the step
  double step_size;   ///< dt of the step
  double time;        ///< flow time after the step
  double gradient_norm;
  const Vertex_matrix* positions;  ///< the positions after the step (valid during the call)
};

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
