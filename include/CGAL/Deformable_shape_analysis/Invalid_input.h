// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_DEFORMABLE_SHAPE_ANALYSIS_INVALID_INPUT_H
#define CGAL_DEFORMABLE_SHAPE_ANALYSIS_INVALID_INPUT_H

#include <stdexcept>

namespace CGAL {
namespace Deformable_shape_analysis {

/// The one exception type for invalid input across the packages: an input that violates a
/// documented precondition (an empty, non-triangle or non-manifold mesh, a NaN coordinate, a
/// label count that does not match, a corrupt or truncated stream or file, an option out of
/// range). The message names the input and the problem. Each package names it in its own
/// namespace (`Surface_mesh_flows::Invalid_input`, `Isosurface_compression::Invalid_input`);
/// the more specific errors derive from it (`Isosurface_compression::Corrupt_stream`, the
/// cortical readers' `Io_error`), so one handler catches them all.
struct Invalid_input : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

}  // namespace Deformable_shape_analysis
}  // namespace CGAL

#endif
