// SPDX-License-Identifier: LGPL-3.0-or-later
// Index loop run by TBB when the library is linked with it. Written here because
// CGAL::for_each routes every call through a std::function, which costs in the O(PQ) loops.
#ifndef CGAL_SURFACE_MESH_MATCHING_INTERNAL_PARALLEL_FOR_H
#define CGAL_SURFACE_MESH_MATCHING_INTERNAL_PARALLEL_FOR_H

#include <cstddef>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#endif

namespace CGAL {
namespace Surface_mesh_matching {
namespace internal {

/// Calls body(i) for i in [0, n); iterations must be independent.
template <class Body>
void parallel_for(std::size_t n, const Body& body) {
#ifdef CGAL_LINKED_WITH_TBB
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 64),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) body(i);
                    });
#else
  for (std::size_t i = 0; i < n; ++i) body(i);
#endif
}

}  // namespace internal
}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
