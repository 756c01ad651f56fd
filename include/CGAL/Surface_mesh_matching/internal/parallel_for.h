// SPDX-License-Identifier: LGPL-3.0-or-later
// The index loop and independent tasks of layer 1, under the names the matching uses.
#ifndef CGAL_SURFACE_MESH_MATCHING_INTERNAL_PARALLEL_FOR_H
#define CGAL_SURFACE_MESH_MATCHING_INTERNAL_PARALLEL_FOR_H

#include <CGAL/Surface_mesh_flows/internal/parallel_for.h>

namespace CGAL {
namespace Surface_mesh_matching {
namespace internal {

using Surface_mesh_flows::internal::capturing_exception;
using Surface_mesh_flows::internal::parallel_for;
using Surface_mesh_flows::internal::parallel_invoke;

}  // namespace internal
}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
